// The numbers the interleave geometry is built from. Included by `ssao::interleave` and by
// build.rs (which builds the deinterleave's draw variants from them), so nothing else spells
// them.

/// The interleave factors a mode can use: factor n splits an image into n x n layers.
pub const FACTORS: [u32; 2] = [2, 4];

/// The jitter table is JITTER_SIZE x JITTER_SIZE entries, tiled over the full-resolution image.
pub const JITTER_SIZE: u32 = 4;

/// Jitter tables of a temporal sequence (`AoParams::jitter_frames` at most): the jitter
/// texture holds them one under the other, and frame k samples with table k mod the
/// sequence's length.
pub const JITTER_SEQUENCE: u32 = 64;

/// Colour attachments one deinterleave draw writes at most (the paper's 8-MRT draws; every
/// Vulkan device offers 8).
pub const MAX_ATTACHMENTS: u32 = 8;
