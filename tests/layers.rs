//! The crate's floor plan, held as it is written in `src/lib.rs`: no module imports one that
//! imports it back, directly or through others, and no module imports from a layer above
//! its own. A file depends on another when it names a path into it (`use crate::a::b`,
//! `crate::a::b::C` inline, `super::`, `self::`); naming a module it lies inside (its own
//! parents, the crate root) is no dependency.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use regex::Regex;

/// Each top-level module's layer: a module may import from its own module and from lower
/// layers only, so two modules of one layer never import each other.
const LAYERS: &[(&str, u32)] = &[
    ("error", 0),
    ("names", 1),
    ("output", 2),
    ("projection", 2),
    ("metrics", 2),
    ("vk", 3),
    ("scene", 3),
    ("shaders", 4),
    ("truth", 4),
    ("ssao", 5),
    ("api", 6),
    ("renderer", 6),
    ("cli", 7),
    ("bench", 8),
    ("quality", 9),
    ("viewer", 9),
];

type Module = Vec<String>;

/// Every `.rs` file under `src/` by its module path (`ssao/passes/mod.rs` is `ssao::passes`;
/// `lib.rs` and `main.rs` are the root).
fn modules(src: &Path) -> BTreeMap<Module, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("src/ is readable") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let relative = path.strip_prefix(src).expect("under src/").with_extension("");
                let mut module: Module = relative.iter().map(|p| p.to_string_lossy().into_owned()).collect();
                if module.last().is_some_and(|m| m == "mod") {
                    module.pop();
                }
                if module == ["lib"] || module == ["main"] {
                    module.clear();
                }
                out.insert(module, path);
            }
        }
    }
    out
}

/// The deepest module file that `path` names.
fn resolve(files: &BTreeMap<Module, PathBuf>, path: &[String]) -> Option<Module> {
    (0..=path.len()).rev().map(|k| path[..k].to_vec()).find(|m| files.contains_key(m))
}

/// Which module files each file depends on.
fn edges(files: &BTreeMap<Module, PathBuf>) -> BTreeMap<Module, BTreeSet<Module>> {
    let comment = Regex::new(r"//[^\n]*").expect("regex");
    let group = Regex::new(r"(?s)\buse\s+(crate|super|self)((?:::\w+)*)::\{([^;]*)\};").expect("regex");
    let path = Regex::new(r"\b(crate|super|self)((?:::\w+)+)").expect("regex");
    let mut out = BTreeMap::new();
    for (module, file) in files {
        let text = comment.replace_all(&std::fs::read_to_string(file).expect("readable"), "").into_owned();
        let base = |kind: &str| -> Module {
            match kind {
                "crate" => Vec::new(),
                "self" => module.clone(),
                _ => module[..module.len().saturating_sub(1)].to_vec(),
            }
        };
        let segments = |s: &str| s.split("::").filter(|p| !p.is_empty()).map(String::from).collect::<Vec<_>>();
        let mut refs: Vec<Module> = Vec::new();
        for c in group.captures_iter(&text) {
            let prefix: Module = base(&c[1]).into_iter().chain(segments(&c[2])).collect();
            // Each item of the group (commas inside a nested group stay with it), nested
            // groups by their first two segments.
            for item in top_level_items(&c[3]) {
                let item = item.split(" as ").next().unwrap_or("").trim();
                let parts: Vec<String> = item
                    .split(['{', '}'])
                    .flat_map(|p| p.split("::"))
                    .map(str::trim)
                    .filter(|p| !p.is_empty() && *p != "self")
                    .map(String::from)
                    .collect();
                refs.push(prefix.iter().cloned().chain(parts.into_iter().take(2)).collect());
            }
        }
        for c in path.captures_iter(&text) {
            refs.push(base(&c[1]).into_iter().chain(segments(&c[2])).collect());
        }
        let targets: BTreeSet<Module> =
            refs.iter().filter_map(|r| resolve(files, r)).filter(|t| t != module && !t.is_empty() && !module.starts_with(t)).collect();
        out.insert(module.clone(), targets);
    }
    out
}

/// The items of a `use` group, split at its own commas, not a nested group's.
fn top_level_items(group: &str) -> Vec<&str> {
    let (mut items, mut depth, mut start) = (Vec::new(), 0i32, 0);
    for (i, ch) in group.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&group[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items.push(&group[start..]);
    items
}

fn name(m: &Module) -> String {
    if m.is_empty() {
        "lib".into()
    } else {
        m.join("/")
    }
}

/// The strongly connected components of more than one file (Tarjan).
fn circles(edges: &BTreeMap<Module, BTreeSet<Module>>) -> Vec<Vec<Module>> {
    struct State<'a> {
        edges: &'a BTreeMap<Module, BTreeSet<Module>>,
        index: BTreeMap<Module, usize>,
        low: BTreeMap<Module, usize>,
        stack: Vec<Module>,
        on: BTreeSet<Module>,
        out: Vec<Vec<Module>>,
    }
    fn visit(s: &mut State, v: &Module) {
        let n = s.index.len();
        s.index.insert(v.clone(), n);
        s.low.insert(v.clone(), n);
        s.stack.push(v.clone());
        s.on.insert(v.clone());
        for w in s.edges.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v.clone(), low);
            } else if s.on.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v.clone(), low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on.remove(&w);
                let done = &w == v;
                component.push(w);
                if done {
                    break;
                }
            }
            if component.len() > 1 {
                s.out.push(component);
            }
        }
    }
    let mut s = State { edges, index: BTreeMap::new(), low: BTreeMap::new(), stack: Vec::new(), on: BTreeSet::new(), out: Vec::new() };
    for v in edges.keys() {
        if !s.index.contains_key(v) {
            visit(&mut s, v);
        }
    }
    s.out
}

fn graph() -> BTreeMap<Module, BTreeSet<Module>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    edges(&modules(&src))
}

#[test]
fn no_module_imports_one_that_imports_it_back() {
    let edges = graph();
    let found = circles(&edges);
    let report: Vec<String> = found
        .iter()
        .map(|c| {
            let members: BTreeSet<&Module> = c.iter().collect();
            let ties: Vec<String> = c
                .iter()
                .flat_map(|a| edges[a].iter().filter(|b| members.contains(b)).map(move |b| format!("  {} -> {}", name(a), name(b))))
                .collect();
            format!("a circle of {} files:\n{}", c.len(), ties.join("\n"))
        })
        .collect();
    assert!(found.is_empty(), "{}", report.join("\n"));
}

#[test]
fn no_module_imports_from_a_layer_above_its_own() {
    let layer = |m: &Module| -> Option<u32> {
        let top = m.first()?;
        let found = LAYERS.iter().find(|(name, _)| name == top).map(|&(_, l)| l);
        assert!(found.is_some(), "src/{top}: a top-level module with no layer in tests/layers.rs; give it one");
        found
    };
    let mut upward = Vec::new();
    for (from, targets) in &graph() {
        let Some(own) = layer(from) else { continue };
        for to in targets {
            let Some(theirs) = layer(to) else { continue };
            if from[0] != to[0] && theirs >= own {
                upward.push(format!("  {} (layer {own}) -> {} (layer {theirs})", name(from), name(to)));
            }
        }
    }
    assert!(upward.is_empty(), "imports from the same layer or above:\n{}", upward.join("\n"));
}

/// The checker itself, on a crate made for it: a circle through a `use` group and an inline
/// path, and a reference to a parent that is none.
#[test]
fn the_checker_finds_a_circle_in_a_made_up_crate() {
    let dir = common::temp_dir("layers");
    let src = dir.join("src");
    std::fs::create_dir_all(src.join("a")).expect("temp dir");
    let files = [
        ("lib.rs", "pub mod a;\npub mod b;\n"),
        ("a/mod.rs", "pub mod inner;\nuse crate::b::{self, Thing};\n"),
        ("a/inner.rs", "use super::super::a; // a parent: no edge\npub fn g() {}\n"),
        ("b.rs", "pub struct Thing;\npub fn f() { crate::a::inner::g() }\n"),
    ];
    for (path, text) in files {
        std::fs::write(src.join(path), text).expect("write");
    }
    let edges = edges(&modules(&src));
    std::fs::remove_dir_all(&dir).expect("clean up");
    let m = |s: &str| s.split('/').map(String::from).collect::<Module>();
    assert_eq!(edges[&m("a")], [m("b")].into());
    assert_eq!(edges[&m("b")], [m("a/inner")].into());
    assert!(edges[&m("a/inner")].is_empty(), "{:?}", edges[&m("a/inner")]);
    assert!(circles(&edges).is_empty(), "a -> b -> a/inner is no circle");
    let mut closed = edges.clone();
    closed.get_mut(&m("a/inner")).expect("a/inner").insert(m("a"));
    let found = circles(&closed);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].len(), 3);
}
