//! Ground truth: near-field ambient occlusion ray traced on the CPU, from the camera and
//! geometry the renderer uses, so that every mode's error can be measured, not only the
//! modes' agreement with each other.
//!
//! Per pixel, the primary ray through the pixel's centre hits the surface point P (pixels
//! that hit nothing are marked and left out of every statistic); from P, offset along the
//! geometric normal (turned toward the eye) against self-hits, N cosine-weighted
//! directions are traced; a hit at distance d within the AO radius R counts with the
//! estimator's falloff 1 - d^2/R^2, and the reference obscurance is 1 - their mean. The
//! directions come from the R2 low-discrepancy sequence, rotated per pixel by a hash of
//! the pixel, so the same input always gives the same image.
//!
//! Beside it, the one-bounce reference of the lit views (`bounce.rs`): the diffuse light
//! one bounce of the sun and the sky brings to each pixel's surface.

mod bounce;
mod cache;
mod tracer;

pub use bounce::BounceTracer;
pub use cache::{cached, cached_bounce, Truth};
pub use tracer::{PixelTruth, PrimaryRays, Tracer, TruthParams};
