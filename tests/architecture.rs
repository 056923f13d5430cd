//! The layers of ARCHITECTURE.md as a test: the modules' `crate::` references
//! outside test code form no cycle, and physics never reaches up into the
//! uncertainty, document or client layers. Read from the sources, so a `use`
//! that breaks a layer fails here before it tangles the crate.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// ARCHITECTURE.md's physics and numerics layers: one vehicle on one road.
const PHYSICS: &[&str] =
    &["params", "model", "modal", "road", "ride", "spectral", "simulate", "modes", "numerics", "error"];

/// The layers above physics, which physics must not import (`stream`, the
/// per-sample random streams, is shared: the ride's road draws from it).
const ABOVE_PHYSICS: &[&str] = &[
    "montecarlo",
    "convergence",
    "catalogue",
    "inputs",
    "sampling",
    "stats",
    "study",
    "sweep",
    "sensitivity",
    "config",
    "output",
    "explain",
    "changes",
    "report",
    "wasm",
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level module a file of `src/` belongs to; `None` for the crate
/// root, the CLI (another crate) and whole-file test modules (`tests.rs`).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    if first == "lib.rs" || first == "bin" || rel.file_name()? == "tests.rs" {
        return None;
    }
    Some(first.trim_end_matches(".rs").to_string())
}

/// `text` as code only: comments dropped, string and char literals emptied
/// (so neither a `crate::` in a message nor a brace in a literal counts).
fn code_only(text: &str) -> String {
    let b: Vec<char> = text.chars().collect();
    let (mut out, mut i) = (String::new(), 0);
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied().unwrap_or(' ');
        if c == '/' && next == '/' {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == '*' {
            i += 2;
            while i + 1 < b.len() && !(b[i] == '*' && b[i + 1] == '/') {
                i += 1;
            }
            i += 2;
        } else if c == 'r' && (next == '#' || next == '"') && (i == 0 || !ident(b[i - 1])) {
            let mut j = i + 1;
            while j < b.len() && b[j] == '#' {
                j += 1;
            }
            if b.get(j) != Some(&'"') {
                out.push(c);
                i += 1;
                continue;
            }
            let hashes = j - i - 1;
            j += 1;
            while j < b.len() && !(b[j] == '"' && (0..hashes).all(|k| b.get(j + 1 + k) == Some(&'#'))) {
                j += 1;
            }
            out.push_str("\"\"");
            i = j + 1 + hashes;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                i += if b[i] == '\\' { 2 } else { 1 };
            }
            out.push_str("\"\"");
            i += 1;
        } else if c == '\'' && next == '\\' {
            // An escaped char literal: up to its closing quote.
            i += 2;
            while i < b.len() && b[i] != '\'' {
                i += 1;
            }
            out.push_str("' '");
            i += 1;
        } else if c == '\'' && b.get(i + 2) == Some(&'\'') {
            out.push_str("' '");
            i += 3;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// `code` (from [`code_only`]) without the items under a `#[cfg(test)]` or
/// `#[cfg(all(test, …))]` attribute: each up to its closing brace or `;`.
fn non_test_code(text: &str) -> String {
    let code = code_only(text);
    let mut out = String::new();
    let mut rest = code.as_str();
    loop {
        let at = ["#[cfg(test)]", "#[cfg(all(test"].iter().filter_map(|p| rest.find(p)).min();
        let Some(at) = at else {
            out.push_str(rest);
            return out;
        };
        out.push_str(&rest[..at]);
        let item = &rest[at..];
        let body = &item[item.find(']').unwrap() + 1..];
        let mut depth = 0i32;
        let mut end = body.len();
        for (i, c) in body.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = i + 1;
                        break;
                    }
                }
                ';' if depth == 0 => {
                    end = i + 1;
                    break;
                }
                _ => {}
            }
        }
        rest = &body[end..];
    }
}

/// The top-level modules named as `crate::X` in `code`.
fn references(code: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for (i, _) in code.match_indices("crate::") {
        if i > 0 && code[..i].chars().next_back().is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // `halfcar_crate::` and the like
        }
        let after = &code[i + "crate::".len()..];
        let name: String = after.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
        if !name.is_empty() {
            found.insert(name);
        } else if let Some(group) = after.strip_prefix('{') {
            // `use crate::{a::X, b}`: each first segment of the group.
            let group = &group[..group.find('}').unwrap_or(group.len())];
            for part in group.split(',') {
                let head: String = part.trim().chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                if !head.is_empty() {
                    found.insert(head);
                }
            }
        }
    }
    found
}

/// Module → the other top-level modules its non-test code references.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let Some(module) = module_of(&src, &file) else { continue };
        let text = std::fs::read_to_string(&file).unwrap();
        let refs = references(&non_test_code(&text));
        let entry = graph.entry(module.clone()).or_default();
        entry.extend(refs.into_iter().filter(|r| *r != module));
    }
    let known: BTreeSet<String> = graph.keys().cloned().collect();
    for deps in graph.values_mut() {
        deps.retain(|d| known.contains(d));
    }
    graph
}

/// A cycle through the graph, if any (depth-first search, its path on the back edge).
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(node.to_string(), 1);
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            match state.get(next.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = path.iter().position(|p| p == next).unwrap();
                    let mut cycle = path[start..].to_vec();
                    cycle.push(next.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(next, graph, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(node.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for node in graph.keys() {
        if state.get(node.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(node, graph, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_reader_sees_imports_and_skips_tests_and_comments() {
    let code = "use crate::a::X;\n// crate::b\nfn f() { crate::c::g(); }\n#[cfg(test)]\nmod tests { use crate::d; fn h() { let _ = ('{', \"}\", r#\"}\"#); } }\nuse crate::{e::Y, f};\n/* crate::g */ fn k<'a>(_: &'a str) { let _ = \"crate::h\"; }\n";
    let refs = references(&non_test_code(code));
    assert_eq!(refs, ["a", "c", "e", "f"].iter().map(|s| s.to_string()).collect());
}

#[test]
fn the_sources_are_read() {
    let g = graph();
    for m in ["montecarlo", "convergence", "config", "simulate", "spectral", "wasm"] {
        assert!(g.contains_key(m), "module {m} not found among {:?}", g.keys());
    }
    assert!(g["wasm"].contains("montecarlo"), "wasm's imports were not read: {:?}", g["wasm"]);
}

#[test]
fn no_import_cycle_between_modules() {
    let g = graph();
    assert_eq!(find_cycle(&g), None, "an import cycle between top-level modules (outside test code)");
}

#[test]
fn physics_imports_no_layer_above_it() {
    let g = graph();
    for &m in PHYSICS {
        let deps = g.get(m).unwrap_or_else(|| panic!("physics module {m} not found"));
        let up: Vec<&String> = deps.iter().filter(|d| ABOVE_PHYSICS.contains(&d.as_str())).collect();
        assert!(up.is_empty(), "physics module {m} imports {up:?} from a layer above it");
    }
}
