// The technique's parameters, each declared once: its field and type, its kind and range
// (and the viewer's slider), its command-line flag, its preset per estimator (in
// `Estimator::ALL`'s order: disk, gtao, bitmask), the estimators that read it, where the tuner may
// move it, and, for one the shaders read as it is, its push-constant member. The crate
// reads this file as `ssao::params` (the `AoParams` struct, presets, validation and the
// `PARAMETERS` table that the command line, the viewer and the tuner iterate); build.rs
// reads it too and adds the `gpu` members to the GLSL push-constant block. A new parameter
// is a row here and its use in `glsl/`. (Plain comments: the file is included in two
// places.)

ao_parameters! {
    /// AO radius in metres.
    radius: f32 = number { range: (0.01, 100.0), slider: (0.01, 3.0) },
        flag "radius", preset [2.0, 2.0, 2.0], for [Disk, Gtao, Bitmask];
    /// Scene units per metre: 100 for a scene modelled in centimetres.
    units_per_metre: f32 = number { range: (1e-4, 1e4) },
        flag "units-per-metre", preset [1.0, 1.0, 1.0], for [Disk, Gtao, Bitmask];
    /// The estimator's radius is the AO radius times this.
    radius_multiplier: f32 = number { range: (0.1, 10.0), slider: (0.1, 3.0) },
        flag "radius-multiplier", preset [1.0, 1.055, 1.055], for [Disk, Gtao, Bitmask], tune (0.5, 3.0);
    /// Disk: a sample counts only where it rises more than this (sine) above the tangent
    /// plane.
    bias: f32 = number { range: (0.0, 0.5), slider: (0.0, 0.5) },
        flag "bias", preset [0.2, 0.2, 0.2], for [Disk], tune (0.0, 0.5);
    /// GTAO and the bitmask: the share of the radius over which a sample's weight fades out,
    /// up to it (the bitmask counts a sample while its weight is above zero, inside the
    /// radius).
    falloff_range: f32 = number { range: (0.01, 1.0), slider: (0.01, 1.0) },
        flag "falloff-range", preset [0.6, 0.372, 0.372], for [Gtao, Bitmask], tune (0.05, 1.0);
    /// GTAO: how much sooner a sample behind the centre fades than one beside it (0: as
    /// soon), against the horizons that thin occluders would otherwise cast.
    thin_occluder: f32 = number { range: (0.0, 1.0), slider: (0.0, 1.0) },
        flag "thin-occluder", preset [0.0, 0.0, 0.0], for [Gtao], tune (0.0, 1.0);
    /// GTAO and the bitmask: slices per pixel, each a plane through the view direction
    /// searched on both sides.
    slices: u32 = count { range: (1, 16), slider: (1, 16) },
        flag "slices", preset [4, 4, 4], for [Gtao, Bitmask], gpu gtao_slices;
    /// GTAO and the bitmask: steps along each side of a slice (in its search for the
    /// horizon; the bitmask's samples).
    steps: u32 = count { range: (1, 32), slider: (1, 16) },
        flag "steps", preset [4, 4, 4], for [Gtao, Bitmask], gpu gtao_steps;
    /// The bitmask: how deep, in metres, every surface is taken to be behind its front
    /// face; a sample occupies the sectors between its front and that far behind it.
    thickness: f32 = number { range: (0.001, 10.0), slider: (0.01, 2.0) },
        flag "thickness", preset [1.0, 1.0, 1.0], for [Bitmask], tune (0.05, 4.0);
    /// The bitmask, where frames give each pixel's far side (`AoDesc::far_side`): a sample
    /// occupies the sectors from its front to this many times its measured depth behind it
    /// (1: the far side itself). A slice's few samples stand for the whole surface between
    /// them, and a span stretched behind each covers what its neighbours would. A far side
    /// further behind than the radius is taken for another surface's (a wall behind a thin
    /// panel), and such a sample ends `thickness` behind its front.
    far_side_scale: f32 = number { range: (0.1, 10.0), slider: (0.5, 5.0) },
        flag "far-side-scale", preset [2.0, 2.0, 2.0], for [Bitmask];
    /// The exponent applied to the AO last.
    power: f32 = number { range: (0.0, 4.0), slider: (0.0, 4.0) },
        flag "power", preset [2.0, 1.419, 1.419], for [Disk, Gtao, Bitmask], tune (0.5, 3.0);
    /// The cross-bilateral blur after the AO passes.
    blur: bool = switch {},
        flag "blur", preset [true, true, true], for [Disk, Gtao, Bitmask];
    /// Cross-bilateral blur sharpness, per metre of depth difference.
    sharpness: f32 = number { range: (0.0, 16.0), slider: (0.0, 16.0) },
        flag "sharpness", preset [8.0, 8.0, 8.0], for [Disk, Gtao, Bitmask];
    /// Per-pixel jitter from the 4x4 table; without, every pixel samples the same way.
    randomize: bool = switch {},
        flag "randomize", preset [true, true, true], for [Disk, Gtao, Bitmask];
    /// Jitter tables in the temporal sequence: frame k samples with table k mod this (1:
    /// the one table, every frame alike), so N frames see 16 N patterns.
    jitter_frames: u32 = count { range: (1, 64), slider: (1, 64) },
        flag "jitter-frames", preset [1, 1, 1], for [Disk, Gtao, Bitmask];
    /// Deinterleaved modes over a jitter sequence, while the camera is still: frame k's
    /// layer passes take their taps from another layer than their own, a displacement of
    /// the k-th point of the ordered dither of the n x n block (each pass still reads one
    /// layer), so that over n x n frames a pixel's taps reach every pixel offset, as at full
    /// resolution, instead of its own layer's pixels alone. Frame 0 is unshifted; so is a
    /// frame whose camera moved (it carries each surface across the layers by itself).
    layer_shift: bool = switch {},
        flag "layer-shift", preset [false, false, false], for [Disk, Gtao, Bitmask];
    /// Accumulate the AO over frames: each frame's AO blended into the last frames'
    /// reprojected history, where the surface is the same (needs AoDesc::history).
    history: bool = switch {},
        flag "history", preset [false, false, false], for [Disk, Gtao, Bitmask];
    /// The history's memory: a pixel's AO is the mean of at most this many frames (32 at
    /// most: a history texel counts up to 31 held, and this frame makes one more).
    history_frames: u32 = count { range: (1, 32), slider: (1, 32) },
        flag "history-frames", preset [16, 16, 16], for [Disk, Gtao, Bitmask];
    /// How far the history's AO may lie outside the range of this frame's AO over the
    /// pixel and its four nearest (AO units; 1: no clamp).
    history_margin: f32 = number { range: (0.0, 1.0), slider: (0.0, 0.5) },
        flag "history-margin", preset [0.1, 0.1, 0.1], for [Disk, Gtao, Bitmask];
    /// The relative view-depth difference beyond which a reprojected pixel is another
    /// surface.
    history_depth: f32 = number { range: (0.001, 1.0), slider: (0.005, 0.2) },
        flag "history-depth", preset [0.03, 0.03, 0.03], for [Disk, Gtao, Bitmask];
    /// The cosine between this frame's normal and the history's below which the surface
    /// changed.
    history_normal: f32 = number { range: (-1.0, 1.0), slider: (0.0, 1.0) },
        flag "history-normal", preset [0.8, 0.8, 0.8], for [Disk, Gtao, Bitmask];
    /// How much faster a moving surface forgets: its history holds at most
    /// history_frames / (1 + this x the pixels it moved since the last frame), because each
    /// frame of motion resamples the history and smooths it (0: as many frames moving as
    /// still).
    history_motion: f32 = number { range: (0.0, 16.0), slider: (0.0, 4.0) },
        flag "history-motion", preset [0.0, 0.0, 0.0], for [Disk, Gtao, Bitmask];
    /// The history's clamp from this frame's statistics: its AO kept within the mean of the
    /// pixel's 3 x 3 neighbourhood plus or minus this many standard deviations, widened by
    /// history_margin (0: the range of the pixel and its four nearest, widened by the margin).
    history_variance: f32 = number { range: (0.0, 8.0), slider: (0.0, 4.0) },
        flag "history-variance", preset [0.0, 0.0, 0.0], for [Disk, Gtao, Bitmask];
    /// Resample the reprojected history with a Catmull-Rom kernel (its 12 taps that carry
    /// weight) where every tap saw the same surface, bilinearly elsewhere: a moving camera
    /// resamples the history every frame, and the bilinear kernel smooths it each time.
    history_sharp: bool = switch {},
        flag "history-sharp", preset [false, false, false], for [Disk, Gtao, Bitmask];
    /// Where no blur follows the history: a pixel whose history holds fewer frames than
    /// this is averaged with its 3 x 3 neighbours of the same surface, fully after one frame
    /// (a disocclusion), less with every frame, not at all from this many on (0: never).
    history_filter: u32 = count { range: (0, 32), slider: (0, 32) },
        flag "history-filter", preset [0, 0, 0], for [Disk, Gtao, Bitmask];
}
