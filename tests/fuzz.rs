//! The loader against a few thousand hostile scenes: structure-aware mutations of the
//! project's own scene (its JSON fields, URIs, node graph, accessors, binary buffer, and the
//! GLB container), made by a seeded generator so a failure reproduces. Each must load or
//! give an error: no panic, no hang (a per-case time limit), bounded memory (a counting
//! allocator). Inputs that once broke the loader live in tests/fuzz-regressions/ and run
//! first. `fuzz/` holds the same loader as a cargo-fuzz target for longer runs.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use deinterleaved_ssao::scene::files::Files;
use deinterleaved_ssao::scene::{generate, load::parse, LoadOptions};
use serde_json::{json, Value};

/// Counts live bytes and their peak, so a case that allocates without bound is caught.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: defers to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract, passed on.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// A case's budget: the loader may hold this much of its own beyond the input.
// Textures too: the material and image checks are part of what a hostile file meets.
const OPTIONS: LoadOptions = LoadOptions { allow_outside: false, max_bytes: 64 << 20, max_triangles: 4_000_000, textures: true };
const MEMORY_LIMIT: usize = 512 << 20;
const TIME_LIMIT: Duration = Duration::from_secs(5);

/// Files in memory: the scene's folder as the case sees it.
struct Memory(HashMap<String, Vec<u8>>);

impl Files for Memory {
    fn read(&self, path: &str, len: u64) -> Result<Vec<u8>, String> {
        let bytes = self.0.get(path).ok_or_else(|| format!("{path:?} is missing"))?;
        if (bytes.len() as u64) < len {
            return Err(format!("{path:?} is shorter than {len} bytes"));
        }
        Ok(bytes[..len as usize].to_vec())
    }
}

/// xorshift64*: small, seeded, the same sequence everywhere.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

fn interesting_number(rng: &mut Rng) -> Value {
    let choices = [
        json!(0),
        json!(1),
        json!(-1),
        json!(2),
        json!(3),
        json!(255),
        json!(65535),
        json!(i32::MAX),
        json!(u32::MAX),
        json!(1u64 << 32),
        json!(1u64 << 53),
        json!(u64::MAX),
        json!(u64::MAX - 7),
        json!(i64::MIN),
        json!(0.5),
        json!(1e308),
        json!(-1e308),
        json!(1e-45),
        json!(5126),
        json!(5125),
        json!(5123),
        json!(5121),
        json!(5120),
    ];
    rng.pick(&choices).clone()
}

/// Every path (JSON pointer) to a value in `v`.
fn paths(v: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => m.iter().for_each(|(k, c)| paths(c, format!("{at}/{k}"), out)),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, c)| paths(c, format!("{at}/{i}"), out)),
        _ => {}
    }
}

/// Sets `key` of the object at `pointer`, where there is one (an earlier mutation may have
/// replaced it with something else).
fn set(g: &mut Value, pointer: &str, key: &str, value: Value) {
    if let Some(Value::Object(m)) = g.pointer_mut(pointer) {
        m.insert(key.to_string(), value);
    }
}

fn len_at(g: &Value, pointer: &str) -> usize {
    g.pointer(pointer).and_then(Value::as_array).map_or(1, Vec::len)
}

fn mutate_json(g: &mut Value, rng: &mut Rng) {
    let mut all = Vec::new();
    paths(g, String::new(), &mut all);
    let target = rng.pick(&all).clone();
    let node_count = len_at(g, "/nodes");
    match rng.below(10) {
        0..=2 => {
            if let Some(v) = g.pointer_mut(&target) {
                *v = interesting_number(rng);
            }
        }
        3 => {
            let replacement = rng.pick(&[json!(null), json!("x"), json!([]), json!({}), json!(true), json!([1, 2, 3])]).clone();
            if let Some(v) = g.pointer_mut(&target) {
                *v = replacement;
            }
        }
        4 => {
            if let Some((parent, key)) = target.rsplit_once('/') {
                match g.pointer_mut(parent) {
                    Some(Value::Object(m)) => {
                        m.remove(key);
                    }
                    Some(Value::Array(a)) if !a.is_empty() => {
                        a.remove(key.parse::<usize>().unwrap_or(0).min(a.len() - 1));
                    }
                    _ => {}
                }
            }
        }
        5 => {
            if let Some(Value::Array(a)) = g.pointer_mut(&target) {
                if let Some(first) = a.first().cloned() {
                    a.push(first);
                }
            }
        }
        6 => {
            // The node graph: children that may form cycles or point nowhere.
            let n = rng.below(node_count);
            let child = if rng.below(4) == 0 { node_count + rng.below(3) } else { rng.below(node_count) };
            set(g, &format!("/nodes/{n}"), "children", json!([child]));
        }
        7 => {
            let uri = *rng.pick(&[
                "../colonnade.bin",
                "/etc/hostname",
                "%FF%FE.bin",
                "colonnade%2Ebin",
                "data:;base64,AAAA",
                "data:application/octet-stream;base64,!!!!",
                "data:,plain",
                "https://example.com/x.bin",
                "",
                "c:colonnade.bin",
                "colonnade.bin",
            ]);
            set(g, "/buffers/0", "uri", json!(uri));
        }
        8 => {
            let a = rng.below(len_at(g, "/accessors"));
            let sparse = json!({
                "count": interesting_number(rng),
                "indices": {"bufferView": rng.below(4), "componentType": interesting_number(rng), "byteOffset": interesting_number(rng)},
                "values": {"bufferView": rng.below(4), "byteOffset": interesting_number(rng)}
            });
            set(g, &format!("/accessors/{a}"), "sparse", sparse);
            if rng.below(2) == 0 {
                if let Some(Value::Object(m)) = g.pointer_mut(&format!("/accessors/{a}")) {
                    m.remove("bufferView");
                }
            }
        }
        _ => {
            let ext = *rng.pick(&["KHR_draco_mesh_compression", "KHR_materials_unlit", "KHR_mesh_quantization", "EXT_unknown"]);
            set(g, "", "extensionsRequired", json!([ext]));
        }
    }
}

fn mutate_bytes(bytes: &mut Vec<u8>, rng: &mut Rng) {
    match rng.below(4) {
        0 if !bytes.is_empty() => {
            let n = rng.below(bytes.len());
            bytes.truncate(n);
        }
        1 => bytes.extend((0..rng.below(64)).map(|_| rng.next() as u8)),
        _ => {
            for _ in 0..1 + rng.below(8) {
                if bytes.is_empty() {
                    break;
                }
                let i = rng.below(bytes.len());
                bytes[i] = match rng.below(3) {
                    0 => 0xFF,
                    1 => 0,
                    _ => rng.next() as u8,
                };
            }
        }
    }
}

/// A GLB of `json` and `bin` (the container's own layout, little-endian).
fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |v: &mut Vec<u8>, with: u8| {
        while !v.len().is_multiple_of(4) {
            v.push(with);
        }
    };
    let (mut j, mut b) = (json.to_vec(), bin.to_vec());
    pad(&mut j, b' ');
    pad(&mut b, 0);
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b);
    out
}

/// Runs one case on a thread of its own; fails (saving the input) on a panic, a hang or a
/// memory peak past the limit.
fn check(case: usize, scene: Vec<u8>, files: HashMap<String, Vec<u8>>) {
    let saved = scene.clone();
    let (tx, rx) = std::sync::mpsc::channel();
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    std::thread::spawn(move || {
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(|| parse(&scene, &Memory(files), &OPTIONS).map(|l| l.scene.triangle_count()));
        let _ = tx.send((outcome.map_err(|_| ()), start.elapsed()));
    });
    let save = |why: &str| {
        let path = common::temp_path(&format!("fuzz-case-{case}.gltf"));
        let _ = std::fs::write(&path, &saved);
        panic!("case {case} {why}; its scene is in {}", path.display());
    };
    match rx.recv_timeout(TIME_LIMIT) {
        Err(_) => save("did not finish in time (a hang?)"),
        Ok((Err(()), _)) => save("panicked"),
        Ok((Ok(_), elapsed)) if elapsed > TIME_LIMIT => save("was too slow"),
        Ok(_) => {}
    }
    let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
    if peak > MEMORY_LIMIT {
        save(&format!("allocated {} MiB", peak >> 20));
    }
}

#[test]
fn the_loader_survives_thousands_of_hostile_scenes() {
    // The regression files first: each once broke a loader.
    let regressions = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-regressions");
    let mut found = 0;
    if let Ok(entries) = std::fs::read_dir(&regressions) {
        for e in entries.flatten() {
            let bytes = std::fs::read(e.path()).expect("regression file");
            check(found, bytes, HashMap::new());
            found += 1;
        }
    }
    assert!(found > 0, "the regression files are in {}", regressions.display());

    let (gltf, bin) = generate::colonnade();
    // DSSAO_FUZZ_SEED and DSSAO_FUZZ_CASES run a longer or different campaign.
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    let mut rng = Rng(env("DSSAO_FUZZ_SEED").unwrap_or(0x005e_ed0f_dea7));
    let start = Instant::now();
    let cases = env("DSSAO_FUZZ_CASES").unwrap_or(4000) as usize;
    let mut loaded = 0;
    for case in 0..cases {
        let mut g = gltf.clone();
        let mut b = bin.clone();
        for _ in 0..1 + rng.below(4) {
            mutate_json(&mut g, &mut rng);
        }
        if rng.below(3) == 0 {
            mutate_bytes(&mut b, &mut rng);
        }
        let json = serde_json::to_vec(&g).expect("json");
        let scene = match rng.below(4) {
            // As a GLB, with the buffer in the container, sometimes the container broken.
            0 => {
                let mut g = g.clone();
                if let Some(buffer) = g.pointer_mut("/buffers/0").and_then(Value::as_object_mut) {
                    buffer.remove("uri");
                }
                let mut bytes = glb(&serde_json::to_vec(&g).expect("json"), &b);
                if rng.below(2) == 0 {
                    let i = 8 + 4 * rng.below(4);
                    let v = interesting_number(&mut rng).as_u64().unwrap_or(0) as u32;
                    bytes[i..i + 4].copy_from_slice(&v.to_le_bytes());
                }
                bytes
            }
            _ => json,
        };
        let files = HashMap::from([(generate::BIN_NAME.to_string(), b)]);
        let before = LIVE.load(Ordering::Relaxed);
        check(found + case, scene.clone(), files.clone());
        // The load itself, again, to count what loads.
        if parse(&scene, &Memory(files), &OPTIONS).is_ok() {
            loaded += 1;
        }
        assert!(LIVE.load(Ordering::Relaxed) <= before + (1 << 20), "case {case} left memory behind");
    }
    println!("{cases} mutated scenes in {:.1} s, {loaded} loaded, the rest refused with an error", start.elapsed().as_secs_f64());
    assert!(loaded > 0 && loaded < cases, "the mutations should both keep and break scenes");
}
