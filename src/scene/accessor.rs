//! glTF accessors read from the JSON and the loaded buffers, checking everything before a
//! byte is touched: every index exists, every offset, stride and count adds up (in checked
//! 64-bit arithmetic) to bytes inside the view and the buffer, the stride holds an element,
//! the component and element types are the ones the attribute needs, a sparse accessor's
//! indices and values lie in their own views and inside the accessor. Nothing here panics
//! or allocates more than the scene's byte budget allows.

use gltf::json::accessor::{ComponentType, Type};
use gltf::json::validation::Checked;
use gltf::json::Root;

/// What an accessor must hold to be read as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// VEC3 of FLOAT (POSITION, NORMAL).
    Vec3F32,
    /// VEC2 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT (TEXCOORD_n).
    Uv,
    /// SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT (indices).
    Index,
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Kind::Vec3F32 => "VEC3 of FLOAT",
            Kind::Uv => "VEC2 of FLOAT, or of normalized UNSIGNED_BYTE or UNSIGNED_SHORT",
            Kind::Index => "SCALAR of UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT",
        })
    }
}

fn component_size(c: ComponentType) -> u64 {
    match c {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

/// Reads little-endian values of `component` at `offset` in `bytes` (checked already).
fn read_u32(bytes: &[u8], offset: usize, component: ComponentType) -> u32 {
    match component {
        ComponentType::U8 | ComponentType::I8 => u32::from(bytes[offset]),
        ComponentType::U16 | ComponentType::I16 => u32::from(u16::from_le_bytes([bytes[offset], bytes[offset + 1]])),
        _ => u32::from_le_bytes([bytes[offset], bytes[offset + 1], bytes[offset + 2], bytes[offset + 3]]),
    }
}

fn read_f32(bytes: &[u8], offset: usize) -> f32 {
    f32::from_le_bytes([bytes[offset], bytes[offset + 1], bytes[offset + 2], bytes[offset + 3]])
}

/// The bytes `[start, start + len)` of a view, or why they are not there.
fn view_bytes<'a>(root: &Root, buffers: &'a [Vec<u8>], view: usize, what: &str) -> Result<(&'a [u8], Option<u64>), String> {
    let v = root.buffer_views.get(view).ok_or_else(|| format!("{what} names buffer view {view}, which does not exist"))?;
    let buffer = buffers
        .get(v.buffer.value())
        .ok_or_else(|| format!("buffer view {view} names buffer {}, which does not exist", v.buffer.value()))?;
    let offset = v.byte_offset.map_or(0, |o| o.0);
    let end = offset.checked_add(v.byte_length.0).ok_or_else(|| format!("buffer view {view}'s offset and length overflow"))?;
    if end > buffer.len() as u64 {
        return Err(format!("buffer view {view} ends at byte {end} but its buffer has {}", buffer.len()));
    }
    Ok((&buffer[offset as usize..end as usize], v.byte_stride.map(|s| s.0 as u64)))
}

/// Checks that `count` elements of `element` bytes, `stride` apart from `offset`, lie in
/// `len` bytes.
fn check_span(count: u64, element: u64, stride: u64, offset: u64, len: u64) -> Result<(), String> {
    if count == 0 {
        return Ok(());
    }
    let span = (count - 1).checked_mul(stride).and_then(|s| s.checked_add(offset)).and_then(|s| s.checked_add(element));
    match span {
        Some(end) if end <= len => Ok(()),
        Some(end) => Err(format!("needs {end} bytes but its buffer view has {len}")),
        None => Err("its count, stride and offset overflow".into()),
    }
}

/// The elements of accessor `index` as `kind`, each a `u32` (indices) or three `f32`s
/// (vectors) in `out`; `max_elements` bounds what it may allocate.
fn read(root: &Root, buffers: &[Vec<u8>], index: usize, kind: Kind, max_elements: u64) -> Result<(u64, Vec<u32>), String> {
    let a = root.accessors.get(index).ok_or_else(|| format!("accessor {index} does not exist"))?;
    let (Checked::Valid(ty), Checked::Valid(component)) = (a.type_, a.component_type) else {
        return Err(format!("accessor {index} has an unknown type or component type"));
    };
    let component = component.0;
    let (want_ty, components) = match kind {
        Kind::Vec3F32 => (Type::Vec3, 3u64),
        Kind::Uv => (Type::Vec2, 2),
        Kind::Index => (Type::Scalar, 1),
    };
    let component_ok = match kind {
        Kind::Vec3F32 => component == ComponentType::F32 && !a.normalized,
        Kind::Uv => {
            (component == ComponentType::F32 && !a.normalized)
                || (matches!(component, ComponentType::U8 | ComponentType::U16) && a.normalized)
        }
        Kind::Index => matches!(component, ComponentType::U8 | ComponentType::U16 | ComponentType::U32),
    };
    if ty != want_ty || !component_ok {
        let normalized = if a.normalized { " (normalized)" } else { "" };
        return Err(format!("accessor {index} is {ty:?} of {component:?}{normalized}; it must be {kind}"));
    }
    let count = a.count.0;
    if count > max_elements {
        return Err(format!("accessor {index} has {count} elements, more than this scene's budget allows"));
    }
    let element = components * component_size(component);
    let mut words = vec![0u32; (count * components) as usize];
    let decode = |bytes: &[u8], at: usize, out: &mut [u32]| {
        for (c, o) in out.iter_mut().enumerate() {
            let offset = at + c * component_size(component) as usize;
            *o = if component == ComponentType::F32 { read_f32(bytes, offset).to_bits() } else { read_u32(bytes, offset, component) };
        }
    };
    if let Some(view) = a.buffer_view {
        let what = format!("accessor {index}");
        let (bytes, stride) = view_bytes(root, buffers, view.value(), &what)?;
        let stride = stride.unwrap_or(element);
        if stride < element {
            return Err(format!("{what}'s byteStride {stride} is smaller than its {element}-byte element"));
        }
        let offset = a.byte_offset.map_or(0, |o| o.0);
        check_span(count, element, stride, offset, bytes.len() as u64).map_err(|e| format!("{what}: {e}"))?;
        for i in 0..count as usize {
            let at = offset as usize + i * stride as usize;
            decode(bytes, at, &mut words[i * components as usize..(i + 1) * components as usize]);
        }
    } else if a.sparse.is_none() {
        return Err(format!("accessor {index} has neither a buffer view nor sparse values"));
    }
    if let Some(sparse) = &a.sparse {
        let n = sparse.count.0;
        if n > count {
            return Err(format!("accessor {index} replaces {n} of its {count} elements"));
        }
        let Checked::Valid(index_type) = sparse.indices.component_type else {
            return Err(format!("accessor {index}'s sparse indices have an unknown component type"));
        };
        let index_type = index_type.0;
        if !matches!(index_type, ComponentType::U8 | ComponentType::U16 | ComponentType::U32) {
            return Err(format!("accessor {index}'s sparse indices are {index_type:?}, not unsigned integers"));
        }
        let what = format!("accessor {index}'s sparse indices");
        let (ib, _) = view_bytes(root, buffers, sparse.indices.buffer_view.value(), &what)?;
        let isize = component_size(index_type);
        check_span(n, isize, isize, sparse.indices.byte_offset.0, ib.len() as u64).map_err(|e| format!("{what}: {e}"))?;
        let what = format!("accessor {index}'s sparse values");
        let (vb, _) = view_bytes(root, buffers, sparse.values.buffer_view.value(), &what)?;
        check_span(n, element, element, sparse.values.byte_offset.0, vb.len() as u64).map_err(|e| format!("{what}: {e}"))?;
        for s in 0..n as usize {
            let target = u64::from(read_u32(ib, sparse.indices.byte_offset.0 as usize + s * isize as usize, index_type));
            if target >= count {
                return Err(format!("accessor {index}'s sparse index {target} is past its {count} elements"));
            }
            let at = sparse.values.byte_offset.0 as usize + s * element as usize;
            let t = target as usize * components as usize;
            decode(vb, at, &mut words[t..t + components as usize]);
        }
    }
    Ok((count, words))
}

/// Accessor `index` as 3-vectors of f32 (finite or not: the caller decides).
pub fn read_vec3(root: &Root, buffers: &[Vec<u8>], index: usize, max_elements: u64) -> Result<Vec<[f32; 3]>, String> {
    let (_, words) = read(root, buffers, index, Kind::Vec3F32, max_elements)?;
    Ok(words.chunks_exact(3).map(|c| [f32::from_bits(c[0]), f32::from_bits(c[1]), f32::from_bits(c[2])]).collect())
}

/// Accessor `index` as texture coordinates (normalized integers mapped to 0..1).
pub fn read_uv(root: &Root, buffers: &[Vec<u8>], index: usize, max_elements: u64) -> Result<Vec<[f32; 2]>, String> {
    let (_, words) = read(root, buffers, index, Kind::Uv, max_elements)?;
    // `read` checked that the accessor exists and has a valid component type.
    let scale = match root.accessors.get(index).map(|a| a.component_type) {
        Some(Checked::Valid(c)) if c.0 == ComponentType::U8 => Some(255.0),
        Some(Checked::Valid(c)) if c.0 == ComponentType::U16 => Some(65535.0),
        _ => None,
    };
    let value = |w: u32| scale.map_or(f32::from_bits(w), |s| w as f32 / s);
    Ok(words.chunks_exact(2).map(|c| [value(c[0]), value(c[1])]).collect())
}

/// Accessor `index` as unsigned indices.
pub fn read_indices(root: &Root, buffers: &[Vec<u8>], index: usize, max_elements: u64) -> Result<Vec<u32>, String> {
    read(root, buffers, index, Kind::Index, max_elements).map(|(_, w)| w)
}
