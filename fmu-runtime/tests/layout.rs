//! The runtime's layout (docs/fmu-contracts.md, "Where the runtime's code lives"): no import circle, between
//! the top-level modules nor between the files (and subfolders) of one folder, and no file much above
//! 400 lines. Read from the sources: every `crate::`, `$crate::`, `super::` and `self::` path outside
//! comments and `#[cfg(test)]` modules, and every `use` of a child module in a `mod.rs`, is resolved to
//! the file that defines it (a `mod.rs` for what a folder re-exports), and each folder's units (its files
//! and subfolders) must form a graph without cycles. A file that imports a sibling through the folder's
//! `mod.rs` re-exports closes a cycle with it (mod.rs re-exports that sibling): siblings name each other.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// "About 400 lines" (the house rule): a file past this is due for a split.
const MAX_LINES: usize = 420;

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// Every .rs file under src/, relative to it.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path.strip_prefix(src()).unwrap().to_path_buf());
        }
    }
}

/// The module path of a file: `core/instance.rs` is [core, instance], `core/mod.rs` and `lib.rs` their folder.
fn module_of(file: &Path) -> Vec<String> {
    let mut parts: Vec<String> = file.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// The file that defines the item at this module path: the deepest module file on the way.
fn file_of(path: &[String]) -> PathBuf {
    let mut dir = PathBuf::new();
    let mut file = PathBuf::from("lib.rs");
    for seg in path {
        if src().join(&dir).join(seg).is_dir() {
            dir.push(seg);
            file = dir.join("mod.rs");
        } else if src().join(&dir).join(format!("{seg}.rs")).is_file() {
            return dir.join(format!("{seg}.rs"));
        } else {
            break;
        }
    }
    file
}

/// The paths of a `use` tree (`a::{b, c::{d, e}}` gives a::b, a::c::d, a::c::e), as segment lists.
fn expand(tree: &str) -> Vec<Vec<String>> {
    let tree = tree.trim();
    let Some(open) = tree.find('{') else {
        let path = tree.split(" as ").next().unwrap();
        return vec![path.split("::").map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect()];
    };
    let prefix: Vec<String> =
        tree[..open].split("::").map(|s| s.trim().to_string()).filter(|s| !s.is_empty()).collect();
    let inner = &tree[open + 1..tree.rfind('}').unwrap()];
    let (mut depth, mut start, mut out) = (0, 0, vec![]);
    let mut parts = vec![];
    for (i, ch) in inner.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&inner[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&inner[start..]);
    for part in parts.into_iter().filter(|p| !p.trim().is_empty()) {
        for tail in expand(part) {
            out.push(prefix.iter().cloned().chain(tail).collect());
        }
    }
    out
}

/// The code of a file without comments and without its `#[cfg(test)]` module (the tests may use anything).
fn code(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        if line.trim_start().starts_with("#[cfg(test)]") {
            break;
        }
        let line = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// The module paths a file refers to, resolved to absolute paths from the crate root.
fn references(file: &Path, text: &str) -> Vec<Vec<String>> {
    let module = module_of(file);
    let is_mod_file = file.ends_with("mod.rs") || file == Path::new("lib.rs");
    let code = code(text);
    let resolve = |path: Vec<String>| -> Option<Vec<String>> {
        let (head, rest) = path.split_first()?;
        match head.as_str() {
            "crate" | "$crate" => Some(rest.to_vec()),
            "self" => Some(module.iter().cloned().chain(rest.iter().cloned()).collect()),
            "super" => {
                let mut base = module.clone();
                let mut rest = rest;
                base.pop();
                while rest.first().is_some_and(|s| s == "super") {
                    base.pop();
                    rest = &rest[1..];
                }
                Some(base.into_iter().chain(rest.iter().cloned()).collect())
            }
            // A mod.rs (or lib.rs) naming one of its children without `self::`.
            child if is_mod_file => {
                let mut own = module.clone();
                own.push(child.to_string());
                let dir = src().join(own.join("/"));
                (dir.is_dir() || dir.with_extension("rs").is_file())
                    .then(|| own.into_iter().chain(rest.iter().cloned()).collect())
            }
            _ => None,
        }
    };
    let mut out = vec![];
    // `use` statements, which may span lines and hold brace trees.
    for statement in code.split(';') {
        let s = statement.trim();
        let s = s
            .strip_prefix("pub(crate) ")
            .or_else(|| s.strip_prefix("pub(super) "))
            .or_else(|| s.strip_prefix("pub "))
            .unwrap_or(s);
        if let Some(tree) = s.strip_prefix("use ") {
            out.extend(expand(tree).into_iter().filter_map(&resolve));
        }
    }
    // Paths in expressions, types and macro bodies: `crate::a::b`, `$crate::a`, `super::a`.
    let bytes = code.as_bytes();
    for start in ["crate::", "super::"] {
        for (i, _) in code.match_indices(start) {
            if i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_') {
                continue;
            }
            let head = if i > 0 && bytes[i - 1] == b'$' { "$crate" } else { start.trim_end_matches("::") };
            let mut end = i + start.len();
            while end < bytes.len()
                && (bytes[end].is_ascii_alphanumeric() || bytes[end] == b'_' || code[end..].starts_with("::"))
            {
                end += if code[end..].starts_with("::") { 2 } else { 1 };
            }
            // A macro (`$crate::export_fmi2!`) lives at the crate root by #[macro_export]: no module edge.
            if code[end..].starts_with('!') || code[end..].starts_with('{') {
                continue;
            }
            let mut path = vec![head.to_string()];
            path.extend(code[i + start.len()..end].split("::").filter(|s| !s.is_empty()).map(str::to_string));
            out.extend(resolve(path));
        }
    }
    out
}

/// A cycle in a graph, if there is one, as the list of its nodes.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        done: &mut BTreeSet<String>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        if let Some(at) = stack.iter().position(|n| n == node) {
            let mut found = stack[at..].to_vec();
            found.push(node.to_string());
            return Some(found);
        }
        if done.contains(node) {
            return None;
        }
        stack.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(found) = visit(next, graph, done, stack) {
                return Some(found);
            }
        }
        stack.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = BTreeSet::new();
    graph.keys().find_map(|n| visit(n, graph, &mut done, &mut vec![]))
}

/// Per folder, the edges between its units (a file or a subfolder), each with a witness file pair.
fn folder_graphs() -> BTreeMap<PathBuf, BTreeMap<String, BTreeSet<String>>> {
    let mut files = vec![];
    sources(&src(), &mut files);
    let mut graphs: BTreeMap<PathBuf, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for file in &files {
        let text = std::fs::read_to_string(src().join(file)).unwrap();
        for path in references(file, &text) {
            let target = file_of(&path);
            if &target == file {
                continue;
            }
            // The deepest common folder, and the unit of each file directly below it.
            let (a, b): (Vec<_>, Vec<_>) = (file.iter().collect(), target.iter().collect());
            let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
            let folder: PathBuf = a[..common].iter().collect();
            let unit = |parts: &[&std::ffi::OsStr]| parts[common].to_string_lossy().into_owned();
            graphs.entry(folder).or_default().entry(unit(&a)).or_default().insert(unit(&b));
        }
    }
    graphs
}

#[test]
fn no_import_circle_between_modules_or_files() {
    let graphs = folder_graphs();
    let cycles: Vec<String> = graphs
        .iter()
        .filter_map(|(folder, graph)| cycle(graph).map(|c| format!("src/{}: {}", folder.display(), c.join(" -> "))))
        .collect();
    assert!(cycles.is_empty(), "import cycles in fmu-runtime/src:\n{}", cycles.join("\n"));
}

#[test]
fn the_top_level_modules_import_in_one_direction() {
    // What the crate doc (lib.rs) promises each folder may import; everything else is a layering error.
    let allowed: &[(&str, &[&str])] = &[
        ("model", &[]),
        ("core", &["model"]),
        ("ffi", &["core", "model"]),
        ("description", &["core", "model"]),
        ("fmi2", &["ffi", "core", "model", "description"]),
        ("fmi3", &["ffi", "core", "model", "description"]),
    ];
    let graphs = folder_graphs();
    let root = graphs.get(Path::new("")).cloned().unwrap_or_default();
    for (unit, targets) in &root {
        if unit == "lib.rs" {
            continue;
        }
        let name = unit.trim_end_matches(".rs");
        let may = allowed.iter().find(|(m, _)| *m == name).map_or_else(
            || panic!("src/{unit} is not a module the layout knows: add it to lib.rs's crate doc and this test"),
            |(_, may)| *may,
        );
        for target in targets {
            let target = target.trim_end_matches(".rs");
            assert!(may.contains(&target), "src/{name} imports {target}, which it may not (it may import {may:?})");
        }
    }
}

#[test]
fn the_checker_sees_a_cycle() {
    // The checker itself: a planted two-file cycle and a three-node one are found, a chain is not.
    let graph = |edges: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            g.entry(a.to_string()).or_default().insert(b.to_string());
        }
        g
    };
    assert!(cycle(&graph(&[("a", "b"), ("b", "a")])).is_some());
    assert!(cycle(&graph(&[("a", "b"), ("b", "c"), ("c", "a")])).is_some());
    assert!(cycle(&graph(&[("a", "b"), ("b", "c"), ("a", "c")])).is_none());
    let file = Path::new("core/instance.rs");
    let found = references(file, "use super::{status::Status, state::{Interface, State}};\nuse crate::model::Model;\n");
    let files: BTreeSet<PathBuf> = found.iter().map(|p| file_of(p)).collect();
    assert!(files.contains(Path::new("model/mod.rs")), "{files:?}");
}

#[test]
fn no_file_much_above_400_lines() {
    let mut files = vec![];
    sources(&src(), &mut files);
    let long: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let n = std::fs::read_to_string(src().join(f)).unwrap().lines().count();
            (n > MAX_LINES).then(|| format!("src/{} has {n} lines", f.display()))
        })
        .collect();
    assert!(long.is_empty(), "split these (about 400 lines at most): {long:?}");
}
