//! How far one image is from another, the one place the differences every comparison in
//! this project reports are computed: PSNR (peak 1.0), mean and largest absolute
//! difference.

/// The differences of a set of value pairs.
#[derive(Clone, Copy, Debug)]
pub struct Differences {
    /// dB; infinite where the images are identical.
    pub psnr_db: f64,
    /// Mean absolute difference.
    pub mean: f64,
    /// Largest absolute difference.
    pub max: f64,
}

/// The differences of `pairs` (a, b).
pub fn differences(pairs: impl IntoIterator<Item = (f64, f64)>) -> Differences {
    let (mut se, mut sum, mut max, mut n) = (0.0, 0.0, 0f64, 0usize);
    for (a, b) in pairs {
        let d = (a - b).abs();
        se += d * d;
        sum += d;
        max = max.max(d);
        n += 1;
    }
    let n = n.max(1) as f64;
    let mse = se / n;
    Differences { psnr_db: if mse == 0.0 { f64::INFINITY } else { -10.0 * mse.log10() }, mean: sum / n, max }
}

/// How close two AO images are.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct Agreement {
    /// dB; infinite for identical images (JSON has no infinity: null there).
    #[serde(deserialize_with = "null_is_infinite")]
    pub psnr_db: f64,
    pub max_diff: f32,
    pub mean_diff: f32,
}

/// A PSNR as JSON holds it: null for identical images.
fn null_is_infinite<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(<Option<f64> as serde::Deserialize>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

/// The agreement of two images of the same size.
pub fn agreement(a: &[f32], b: &[f32]) -> Agreement {
    assert_eq!(a.len(), b.len(), "images of different sizes");
    let d = differences(a.iter().zip(b).map(|(&x, &y)| (f64::from(x), f64::from(y))));
    Agreement { psnr_db: d.psnr_db, max_diff: d.max as f32, mean_diff: d.mean as f32 }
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
