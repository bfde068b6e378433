//! How far an AO image is from the reference, over the pixels the reference covers: PSNR and
//! mean absolute error as rendered, and again after the least-squares gain and offset that
//! bring it closest (an SSAO's intensity is a look, chosen by bias and power, not physics:
//! the fitted numbers say how well it places occlusion, the raw ones how well it is scaled
//! as rendered), SSIM of the fitted image, and the correlation.

use image_compare::Algorithm;

/// PSNR (peak 1) and mean absolute error of one image against another.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Error {
    pub psnr_db: f64,
    pub mae: f64,
}

#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Comparison {
    pub raw: Error,
    /// `gain * ao + offset` fitted to the reference by least squares.
    pub gain: f64,
    pub offset: f64,
    pub fitted: Error,
    /// SSIM (8x8 windows) of the fitted image against the reference; uncovered pixels are
    /// the reference's in both.
    pub ssim: f64,
    /// Pearson's correlation with the reference (what no gain or offset changes).
    pub correlation: f64,
}

fn error(pairs: impl Iterator<Item = (f64, f64)>) -> Error {
    let d = crate::metrics::differences(pairs);
    Error { psnr_db: d.psnr_db, mae: d.mean }
}

/// `ao` against `reference` over the pixels where `covered` holds (`width` x `height`).
pub fn compare(ao: &[f32], reference: &[f32], covered: &[bool], (width, height): (u32, u32)) -> Comparison {
    let pairs = || ao.iter().zip(reference).zip(covered).filter(|(_, &c)| c).map(|((&a, &r), _)| (f64::from(a), f64::from(r)));
    let n = pairs().count().max(1) as f64;
    let (mx, my) = pairs().fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x, sy + y));
    let (mx, my) = (mx / n, my / n);
    let (sxy, sxx, syy) = pairs()
        .fold((0.0, 0.0, 0.0), |(sxy, sxx, syy), (x, y)| (sxy + (x - mx) * (y - my), sxx + (x - mx) * (x - mx), syy + (y - my) * (y - my)));
    let correlation = if sxx > 0.0 && syy > 0.0 { sxy / (sxx * syy).sqrt() } else { 0.0 };
    // A constant image fits best as a constant: the mean.
    let gain = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let offset = my - gain * mx;
    let fit = |x: f64| gain * x + offset;
    let fitted_image: Vec<f32> =
        ao.iter().zip(reference).zip(covered).map(|((&a, &r), &c)| if c { fit(f64::from(a)) as f32 } else { r }).collect();
    let gray = |v: &[f32]| {
        let bytes = v.iter().map(|&x| (x.clamp(0.0, 1.0) * 255.0).round() as u8).collect();
        image::GrayImage::from_raw(width, height, bytes)
    };
    let ssim = match (gray(&fitted_image), gray(reference)) {
        (Some(a), Some(b)) => image_compare::gray_similarity_structure(&Algorithm::MSSIMSimple, &a, &b).map_or(f64::NAN, |s| s.score),
        _ => f64::NAN,
    };
    Comparison { raw: error(pairs()), gain, offset, fitted: error(pairs().map(|(x, y)| (fit(x), y))), ssim, correlation }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scaled_image_fits_exactly() {
        let reference: Vec<f32> = (0..64).map(|i| 0.2 + 0.01 * i as f32).collect();
        let ao: Vec<f32> = reference.iter().map(|r| (r - 0.1) * 0.5).collect();
        let c = compare(&ao, &reference, &[true; 64], (8, 8));
        assert!((c.gain - 2.0).abs() < 1e-5 && (c.offset - 0.1).abs() < 1e-5, "{c:?}");
        assert!(c.fitted.psnr_db > 90.0 && c.raw.psnr_db < 20.0);
    }
}
