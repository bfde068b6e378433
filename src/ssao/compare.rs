//! How close two AO images are: PSNR (peak 1.0) and the largest difference.

#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Agreement {
    /// dB; infinite for identical images.
    pub psnr_db: f64,
    pub max_diff: f32,
    pub mean_diff: f32,
}

pub fn agreement(a: &[f32], b: &[f32]) -> Agreement {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    let (mut se, mut sum, mut max) = (0f64, 0f64, 0f32);
    for (&x, &y) in a.iter().zip(b) {
        let d = (x - y).abs();
        se += f64::from(d) * f64::from(d);
        sum += f64::from(d);
        max = max.max(d);
    }
    let n = a.len().max(1) as f64;
    let mse = se / n;
    Agreement { psnr_db: if mse == 0.0 { f64::INFINITY } else { -10.0 * mse.log10() }, max_diff: max, mean_diff: (sum / n) as f32 }
}

#[cfg(test)]
mod tests {
    #[test]
    fn psnr_of_a_known_difference() {
        let a = vec![0.5f32; 100];
        let mut b = a.clone();
        b[0] = 0.6; // mse = 0.01 / 100 = 1e-4 -> 40 dB
        let g = super::agreement(&a, &b);
        assert!((g.psnr_db - 40.0).abs() < 1e-3, "{}", g.psnr_db);
        assert!((g.max_diff - 0.1).abs() < 1e-6);
        assert!(super::agreement(&a, &a).psnr_db.is_infinite());
    }
}
