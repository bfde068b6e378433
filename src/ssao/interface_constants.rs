// The interface between the passes and their GLSL, declared once: the constants both sides
// use and the push-constant block every full-screen and compute pass shares. The crate
// reads this file as `ssao::interface` (Rust constants and the `PassConstants` struct);
// build.rs reads it too and writes it out as the GLSL include `interface.glsl` (#defines
// and the `Push` block), so nothing here is spelled twice. Each side defines what
// `shader_interface!` makes of it. (Plain comments: the file is included in two places.)

shader_interface! {
    constants {
        /// `flags`: per-pixel jitter from the 4x4 table (off: the same jitter everywhere).
        FLAG_RANDOMIZE: i32 = 1;
        /// `flags`: with MSAA, every sample takes sample 0's AO.
        FLAG_AO_SAMPLE0: i32 = 2;
        /// `flags`: an orthographic projection.
        FLAG_ORTHO: i32 = 4;
        /// `flags`: depth is 0 at near and 1 at far.
        FLAG_STANDARD_Z: i32 = 8;
        /// `flags`: the projection has a far plane, where depth reaches its far end.
        FLAG_FINITE_FAR: i32 = 16;
        /// `flags`: the depth input is linear view depth already.
        FLAG_LINEAR_DEPTH: i32 = 32;
        /// `flags`: the layer passes take their taps from the layer this frame's shift names
        /// (`AoParams::layer_shift`, src/ssao/interleave.rs `Interleave::shift`), which
        /// `PassConstants::for_interleave` writes into the FLAGS_TAP_SHIFT bits.
        FLAG_LAYER_SHIFT: i32 = 64;
        /// `flags` bits 8 to 11: the MSAA samples the composite resolves.
        FLAGS_SAMPLES_SHIFT: i32 = 8;
        /// `flags` bits 12 to 17: the depth mip chain's last level.
        FLAGS_MIP_SHIFT: i32 = 12;
        /// `flags` bits 18 to 21: a layer pass's displacement of its taps this frame, x then
        /// y, each two bits of two's complement (-2 to 1; 0: none).
        FLAGS_TAP_SHIFT: i32 = 18;

        /// The composite's `mode`: AO only.
        SHOW_AO: i32 = 0;
        /// The composite's `mode`: AO times a headlight shading.
        SHOW_COMPOSITE: i32 = 1;
        /// The composite's `mode`: the difference of two modes' AO, scaled up.
        SHOW_DIFF: i32 = 2;
        /// The composite's `mode`: the linear view depth.
        SHOW_DEPTH: i32 = 3;
        /// The composite's `mode`: the normals the AO passes read.
        SHOW_NORMALS: i32 = 4;
        /// The composite's `mode`: the frames each pixel's history holds.
        SHOW_HISTORY: i32 = 5;
        /// The history's texel (R16_UINT, glsl/include/history_texel.glsl): the frames it
        /// holds in its low bits, this many (0: none).
        HISTORY_FRAME_BITS: i32 = 5;
        /// The most frames a history texel counts (all its frame bits set). A frame blends
        /// in at 1 / (frames held + 1), so the mean reaches one frame more than this.
        HISTORY_MAX_FRAMES: i32 = 31;
        /// The history texel's AO, in its other 11 bits: a whole number of steps of
        /// 1 / HISTORY_AO_LEVELS from 0 to 1.
        HISTORY_AO_LEVELS: i32 = 2047;

        /// A per-axis blur pass's `mode`: horizontal.
        BLUR_AXIS_X: i32 = 0;
        /// A per-axis blur pass's `mode`: vertical.
        BLUR_AXIS_Y: i32 = 1;
        /// Taps on each side of the blur's centre (7 in all).
        BLUR_RADIUS: i32 = 3;

        /// Where a full-resolution mode's taps come from: the linear depth itself.
        TAPS_FULL: i32 = 0;
        /// Where a full-resolution mode's taps come from: a half-resolution depth.
        TAPS_HALF: i32 = 1;
        /// Where a full-resolution mode's taps come from: SAO's depth mip chain.
        TAPS_MIPS: i32 = 2;

        /// The disk estimator's directions per pixel.
        NUM_DIRECTIONS: i32 = 8;
        /// The disk estimator's steps per direction.
        NUM_STEPS: i32 = 4;
        /// The estimator of an AO pass (`ESTIMATOR_CONSTANT_ID`): the sample's disk sampling.
        ESTIMATOR_DISK: i32 = 0;
        /// The estimator of an AO pass: the horizon-based slice integral (GTAO).
        ESTIMATOR_GTAO: i32 = 1;
        /// The estimator of an AO pass: GTAO's slices with a visibility bitmask of
        /// BITMASK_SECTORS sectors per slice (Therrien et al. 2023), each sample occupying the
        /// angles from its front face to the point a thickness behind it.
        ESTIMATOR_BITMASK: i32 = 2;
        /// The bitmask's sectors per slice (the bits of a uint), evenly spaced in the
        /// cosine-weighted measure of the slice's half circle around the normal.
        BITMASK_SECTORS: i32 = 32;
        /// The GTAO slice count whose directions are the first half of the disk's, so that
        /// the jitter table's rotation (within one direction's sector) spreads them evenly;
        /// other counts (`AoParams::slices`) space theirs pi / slices apart.
        GTAO_SLICES: i32 = 4;

        /// Specialisation constant: a compute shader's workgroup width.
        WORKGROUP_X_CONSTANT_ID: u32 = 0;
        /// Specialisation constant: a compute shader's workgroup height.
        WORKGROUP_Y_CONSTANT_ID: u32 = 1;
        /// Specialisation constant: the interleave factor (glsl/include/interleave.glsl).
        INTERLEAVE_CONSTANT_ID: u32 = 2;
        /// Specialisation constant: the jitter table's side.
        JITTER_SIZE_CONSTANT_ID: u32 = 3;
        /// Specialisation constant: a full-resolution mode's TAPS_*.
        TAPS_CONSTANT_ID: u32 = 4;
        /// Specialisation constant: the random mode's shuffled direction order.
        SHUFFLED_CONSTANT_ID: u32 = 5;
        /// Specialisation constant: the composite's split view.
        SPLIT_VIEW_CONSTANT_ID: u32 = 6;
        /// Specialisation constant: an AO pass's ESTIMATOR_*.
        ESTIMATOR_CONSTANT_ID: u32 = 7;
        /// Specialisation constant: the VARIANT_* bits of the layer passes' arithmetic.
        VARIANT_CONSTANT_ID: u32 = 8;
        /// Specialisation constant: an AO pass reads each pixel's far side
        /// (`AoDesc::far_side`), where the bitmask's samples end (stretched by
        /// `estimator.w`) if it lies behind their front within the radius; read where each
        /// sample's depth is read. Off, the passes compile as they would without one.
        FAR_SIDE_CONSTANT_ID: u32 = 9;
        /// Specialisation constant: the history clamps to its 3 x 3's mean and deviation
        /// (`AoParams::history_variance` > 0), not to the plus's range.
        HISTORY_VARIANCE_CONSTANT_ID: u32 = 10;
        /// Specialisation constant: the history resamples with Catmull-Rom where every tap
        /// agrees (`AoParams::history_sharp`).
        HISTORY_SHARP_CONSTANT_ID: u32 = 11;
        /// A layer pass tests "is this sample the centre" on layer texels, not on the
        /// full-resolution pixels they stand for.
        VARIANT_TEXEL_CENTRE: i32 = 1;
        /// A layer pass places a sample from its layer texel with one multiply-add and a min
        /// per axis, not from the full-resolution pixel it stands for.
        VARIANT_LAYER_POSITION: i32 = 2;
        /// A layer pass computes every sample's term and selects it by the centre test,
        /// instead of branching around the term.
        VARIANT_SELECT_CENTRE: i32 = 4;
    }

    /// The push constants of every full-screen and compute pass.
    push_constants PassConstants {
        /// The full-resolution image's size, in pixels.
        full_size: vec2,
        inv_full_size: vec2,
        /// tan(fov / 2) on x and y; orthographic: the half extents (xmag, ymag).
        tan_half: vec2,
        /// The layer size of a layer pass's interleave.
        layer_size: vec2,
        /// The per-pass jitter of a deinterleaved layer pass.
        jitter: vec4,
        /// What the frame's estimator needs beside the radius. Disk: (-1 / R^2, bias,
        /// 1 / (1 - bias), 0); GTAO: (-1 / (R * falloff range), 1 / falloff range, 1 + the
        /// thin-occluder compensation, 0); the bitmask: (GTAO's two, the thickness in view
        /// units, the far-side scale).
        estimator: vec4,
        /// R, the effective radius (the AO radius times its multiplier), in view units.
        radius: float,
        /// 0.5 * H / tan_half.y: view units (at z = 1 in perspective) to pixels.
        radius_to_screen: float,
        power: float,
        /// Blur sharpness per view unit.
        sharpness: float,
        near_z: float,
        /// The background's depth (orthographic: the far plane).
        far_z: float,
        /// The layer index (AO pass) or first layer (deinterleave).
        layer: int,
        /// The blur axis (BLUR_AXIS_*), or the composite's output (SHOW_*).
        mode: int,
        /// FLAG_* bits.
        flags: int,
        /// The MSAA sample a per-sample pass works on.
        sample_index: int,
        /// The composite's magnifier centre, in pixels (-1: none). (Before split_x, where
        /// an ivec2 needs no padding in the block.)
        lens: ivec2,
        /// The composite shows the compared mode right of this column (-1: not split).
        split_x: int,
        /// The jitter table of this frame's place in its temporal sequence (a row of 4x4
        /// tables in the jitter texture; 0 without a sequence).
        jitter_frame: int,
        /// The technique's parameters that the shaders read as they are, each under its
        /// table name (the `gpu` rows of params_table.rs, in order).
        params: parameters,
    }

    /// The history pass's per-frame data (a uniform buffer, std140), written into the
    /// frame's command buffer before the pass reads it.
    buffer TemporalData {
        /// This frame's view space (the AO passes': x right, y down, z forward) to the
        /// previous frame's, column-major.
        reproject: mat4,
        /// (most frames, margin, relative depth tolerance, least normal cosine).
        limits: vec4,
        /// (1: forget the history, 1: reproject by the given motion vectors, 0, 0).
        state: ivec4,
        /// (how much faster a moving surface forgets, the variance clamp's width in standard
        /// deviations (0: the plus's range), the frames below which the unblurred result is
        /// filtered (0: never), 1: resample with Catmull-Rom where every tap agrees).
        motion: vec4,
        /// (the motion vectors' scale to pixels in x and y, 0, 0): `Temporal::velocity_scale`.
        velocity: vec4,
    }
}
