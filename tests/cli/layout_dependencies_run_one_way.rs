//! The dependencies run one way, as the README and the module docs say. This reads every
//! `crate::…` path in the code of `src/` (comments left out) and checks the layers of
//! `docs/architecture.md`: a folder imports only folders of lower layers, the two models
//! never import each other, inside the off-lattice model the same holds for its folders,
//! and no settling method imports the checks that judge it; and no files import each
//! other round a circle (the module cycles of before). It also checks that
//! `docs/architecture.md` names every folder and file of `src/`, so the page cannot fall
//! behind the code unnoticed.
//!
//! Pins: the README and the module docs claimed in three places that the dependencies ran
//! one way while the code had three module cycles (scene ↔ import ↔ overlaps ↔ resources,
//! checkpoint ↔ cycles, settling ↔ every settling method).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The layers of `src/`, lowest first; a folder may import its own layer's folder only if
/// it is itself, and any folder of a lower layer.
const LAYERS: &[&[&str]] = &[
    &["core"],
    &["io"],
    &["scene"],
    &["lattice", "offlattice"],
    &["run"],
    &["studies"],
];

/// The folders of `src/offlattice/`, lowest first, with the same rule.
const OFFLATTICE_LAYERS: &[&[&str]] = &[
    &["contact"],
    &["model"],
    &["picture", "settle"],
    &["cycles"],
    &["checks", "structure"],
];

fn rank(layers: &[&[&str]], name: &str) -> Option<usize> {
    layers.iter().position(|l| l.contains(&name))
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every `crate::a::b` path in the code lines of `text` (line and block comments removed,
/// doc comments included), as (a, b).
fn crate_paths(text: &str) -> Vec<(String, String)> {
    let mut code = String::new();
    let mut in_block = false;
    for line in text.lines() {
        let mut l = line;
        if in_block {
            match l.find("*/") {
                Some(i) => {
                    l = &l[i + 2..];
                    in_block = false;
                }
                None => continue,
            }
        }
        if let Some(i) = l.find("/*") {
            in_block = !l[i..].contains("*/");
            l = &l[..i];
        }
        if let Some(i) = l.find("//") {
            l = &l[..i];
        }
        code.push_str(l);
        code.push('\n');
    }
    let mut out = Vec::new();
    let mut rest = code.as_str();
    while let Some(i) = rest.find("crate::") {
        let after = &rest[i + 7..];
        let ident = |s: &str| -> String {
            s.chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect()
        };
        let a = ident(after);
        let b = after[a.len()..]
            .strip_prefix("::")
            .map(ident)
            .unwrap_or_default();
        out.push((a, b));
        rest = &after[..];
    }
    out
}

#[test]
fn every_import_runs_down_the_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    let mut wrong = Vec::new();
    let mut seen = 0;
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let parts: Vec<String> = rel
            .iter()
            .map(|c| c.to_string_lossy().trim_end_matches(".rs").to_string())
            .collect();
        if parts.len() < 2 {
            continue; // lib.rs, main.rs: the roots may name everything.
        }
        if parts[0] == "cli" {
            continue; // the binary's commands sit above every layer.
        }
        let top = parts[0].as_str();
        let my = rank(LAYERS, top).unwrap_or_else(|| panic!("{top}: folder in no layer"));
        let text = std::fs::read_to_string(f).unwrap();
        for (a, b) in crate_paths(&text) {
            seen += 1;
            let theirs = rank(LAYERS, &a).unwrap_or_else(|| panic!("{a}: folder in no layer"));
            if a != top && theirs >= my {
                wrong.push(format!(
                    "{}: imports crate::{a} (layer {theirs} >= {my})",
                    rel.display()
                ));
            }
            if top == "offlattice" && a == "offlattice" && parts.len() >= 3 {
                let mine = parts[1].as_str();
                let my_sub = rank(OFFLATTICE_LAYERS, mine)
                    .unwrap_or_else(|| panic!("offlattice/{mine}: in no layer"));
                let their_sub = rank(OFFLATTICE_LAYERS, &b)
                    .unwrap_or_else(|| panic!("offlattice/{b}: in no layer"));
                if b != mine && their_sub >= my_sub {
                    wrong.push(format!(
                        "{}: imports crate::offlattice::{b} (layer {their_sub} >= {my_sub})",
                        rel.display()
                    ));
                }
            }
        }
    }
    // The checker must have read the code's imports (a broken reader finds none).
    assert!(seen > 200, "only {seen} crate paths found");
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The identifiers `a`, `b`, … of a path `a::b::…` at the start of `t`.
fn segments(mut t: &str) -> Vec<String> {
    let mut segs = Vec::new();
    loop {
        let id: String = t
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if id.is_empty() {
            break;
        }
        t = &t[id.len()..];
        segs.push(id);
        match t.strip_prefix("::") {
            Some(r) => t = r,
            None => break,
        }
    }
    segs
}

/// Every `crate::a::b::…` path in the code lines of `text`, as its segments.
fn crate_paths_full(text: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let code: String = text
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut rest = code.as_str();
    while let Some(i) = rest.find("crate::") {
        let after = &rest[i + 7..];
        out.push(segments(after));
        rest = after;
    }
    out
}

/// The module path of a file of `src/`: `a/b/c.rs` is `a::b::c`, `a/b/mod.rs` is `a::b`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut segs: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if segs
        .last()
        .is_some_and(|s| s == "mod" || s == "lib" || s == "main")
    {
        segs.pop();
    }
    segs
}

/// Every `super::…` (and `super::super::…`) path in the code lines of `text`, a file of
/// the module `module`, made absolute (the segments after `crate::`).
fn super_paths(text: &str, module: &[String]) -> Vec<Vec<String>> {
    let code: String = text
        .lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("super::") {
        let i = from + k;
        let before = &code[..i];
        let after_all = &code[i..];
        from = i + 7;
        // Only the first `super` of a chain, not one inside an identifier.
        if before.ends_with("::") || before.ends_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let mut t = after_all;
        let mut ups = 0;
        while let Some(r) = t.strip_prefix("super::") {
            ups += 1;
            t = r;
        }
        // `super` of module a::b is a, whether the module is a/b.rs or a/b/mod.rs.
        if ups > module.len() {
            continue;
        }
        let mut segs: Vec<String> = module[..module.len() - ups].to_vec();
        segs.extend(segments(t));
        out.push(segs);
    }
    out
}

/// The file of `src/` that a path's module prefix names: the longest prefix that is a
/// file (`a/b.rs` or `a/b/mod.rs`).
fn file_of(src: &Path, segs: &[String]) -> Option<PathBuf> {
    (1..=segs.len()).rev().find_map(|k| {
        let base = segs[..k].iter().fold(src.to_path_buf(), |p, s| p.join(s));
        let f = base.with_extension("rs");
        if f.is_file() {
            return Some(f);
        }
        let m = base.join("mod.rs");
        m.is_file().then_some(m)
    })
}

#[test]
fn no_two_files_import_each_other_round_a_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    files.sort();
    let index = |f: &Path| files.iter().position(|g| g == f).unwrap();
    let mut edges: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); files.len()];
    for (i, f) in files.iter().enumerate() {
        let text = std::fs::read_to_string(f).unwrap();
        let module = module_of(&src, f);
        let relative = super_paths(&text, &module);
        for segs in crate_paths_full(&text).into_iter().chain(relative) {
            if let Some(to) = file_of(&src, &segs) {
                let j = index(&to);
                // A module's own mod.rs declares its children: that is not an import.
                if j != i && !(to.ends_with("mod.rs") && f.starts_with(to.parent().unwrap())) {
                    edges[i].insert(j);
                }
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        v: usize,
        edges: &[BTreeSet<usize>],
        state: &mut [u8],
        stack: &mut Vec<usize>,
    ) -> Option<Vec<usize>> {
        state[v] = 1;
        stack.push(v);
        for &w in &edges[v] {
            if state[w] == 1 {
                let at = stack.iter().position(|&x| x == w).unwrap();
                return Some(stack[at..].to_vec());
            }
            if state[w] == 0 {
                if let Some(c) = visit(w, edges, state, stack) {
                    return Some(c);
                }
            }
        }
        stack.pop();
        state[v] = 2;
        None
    }
    let mut state = vec![0u8; files.len()];
    let n_edges: usize = edges.iter().map(|e| e.len()).sum();
    assert!(n_edges > 150, "only {n_edges} imports between files found");
    for v in 0..files.len() {
        if state[v] == 0 {
            if let Some(c) = visit(v, &edges, &mut state, &mut Vec::new()) {
                let names: Vec<String> = c
                    .iter()
                    .map(|&i| files[i].strip_prefix(&src).unwrap().display().to_string())
                    .collect();
                panic!("module cycle: {}", names.join(" -> "));
            }
        }
    }
}

#[test]
fn super_paths_are_read_as_the_modules_they_name() {
    // `super::` in a/b/c.rs names a::b, in a/b/mod.rs names a; chains climb once per
    // `super`, and a `super` inside a longer path or a comment is not another import.
    let m = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let text =
        "use super::table::Quantity;\nlet x = super::super::fit::power_law(a);\n// super::gone\n";
    assert_eq!(
        super_paths(text, &m(&["studies", "reproduce", "analyse", "figures"])),
        vec![
            m(&["studies", "reproduce", "analyse", "table", "Quantity"]),
            m(&["studies", "reproduce", "fit", "power_law"]),
        ]
    );
    let src = Path::new("/x/src");
    assert_eq!(
        module_of(src, Path::new("/x/src/a/b/mod.rs")),
        m(&["a", "b"])
    );
    assert_eq!(
        module_of(src, Path::new("/x/src/a/b/c.rs")),
        m(&["a", "b", "c"])
    );
}

#[test]
fn the_reader_sees_a_wrong_import() {
    // The checker can fail: a model file that imports the run loop is caught, a comment
    // that names it is not.
    let bad = "use crate::run::checkpoint::Checkpoint;\n// crate::studies::compare\n";
    let paths = crate_paths(bad);
    assert_eq!(paths, vec![("run".into(), "checkpoint".into())]);
    assert!(rank(LAYERS, "run").unwrap() > rank(LAYERS, "offlattice").unwrap());
}

#[test]
fn architecture_page_names_every_folder_and_file() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let page = std::fs::read_to_string(root.join("docs/architecture.md")).unwrap();
    let src = root.join("src");
    let mut files = Vec::new();
    rs_files(&src, &mut files);
    let mut missing = BTreeSet::new();
    for f in &files {
        let rel = f
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let dir = f
            .parent()
            .unwrap()
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        // A folder by its path, a file by its name under its folder's entry (mod.rs aside).
        if !page.contains(&format!("`{dir}/`")) && dir != "src" {
            missing.insert(format!("{dir}/"));
        }
        if name != "mod.rs"
            && !page.contains(&format!("`{}`", name.trim_end_matches(".rs")))
            && !page.contains(&rel)
        {
            missing.insert(rel);
        }
    }
    assert!(
        missing.is_empty(),
        "docs/architecture.md does not name: {missing:?}"
    );
}

/// The length in lines of every `fn` of `text` (from its `fn` line to the line of its
/// closing brace), by counting braces outside string literals and line comments; a
/// declaration without a body (a trait's) is skipped.
fn function_lengths(text: &str) -> Vec<(String, usize)> {
    let code: Vec<String> = text
        .lines()
        .map(|l| {
            // Char literals that would read as a string's quote or as a brace go first,
            // then string literals (escapes included), then a line comment.
            let l = l
                .replace("'\\\"'", "")
                .replace("'\"'", "")
                .replace("'{'", "")
                .replace("'}'", "");
            let mut out = String::new();
            let mut chars = l.chars();
            while let Some(c) = chars.next() {
                if c == '"' {
                    while let Some(d) = chars.next() {
                        if d == '\\' {
                            chars.next();
                        } else if d == '"' {
                            break;
                        }
                    }
                } else {
                    out.push(c);
                }
            }
            match out.find("//") {
                Some(k) => out[..k].to_string(),
                None => out,
            }
        })
        .collect();
    let mut lengths = Vec::new();
    for (i, line) in code.iter().enumerate() {
        let t = line.trim_start();
        let t = t
            .strip_prefix("pub(crate) ")
            .or_else(|| t.strip_prefix("pub(super) "))
            .or_else(|| t.strip_prefix("pub "))
            .unwrap_or(t);
        let t = t.strip_prefix("const ").unwrap_or(t);
        let Some(rest) = t.strip_prefix("fn ") else {
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let (mut depth, mut started) = (0i64, false);
        for (j, l) in code.iter().enumerate().skip(i) {
            let opens = l.matches('{').count() as i64;
            depth += opens - l.matches('}').count() as i64;
            started |= opens > 0;
            if started && depth <= 0 {
                lengths.push((name.clone(), j - i + 1));
                break;
            }
            if !started && l.trim_end().ends_with(';') {
                break;
            }
        }
    }
    lengths
}

#[test]
fn function_lengths_counts_a_hand_worked_case() {
    let text = "fn a() {\n    let s = \"{\";\n    if x { y } // }\n    let q = '\"';\n}\ntrait T {\n    fn b(&self);\n}\npub fn c() -> u8 { 1 }\n";
    assert_eq!(
        function_lengths(text),
        vec![("a".to_string(), 5), ("c".to_string(), 1)]
    );
}

/// The sizes the redesign keeps: no function longer than 150 lines and no file longer than
/// 800 in the library (`src/`) and the benchmarks (`benchmarks/src/`), so that each stays
/// readable as one piece.
#[test]
fn no_function_over_150_lines_and_no_file_over_800() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    rs_files(&root.join("src"), &mut files);
    rs_files(&root.join("benchmarks/src"), &mut files);
    let mut over = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let rel = f.strip_prefix(root).unwrap().display().to_string();
        let lines = text.lines().count();
        if lines > 800 {
            over.push(format!("{rel}: {lines} lines"));
        }
        for (name, n) in function_lengths(&text) {
            if n > 150 {
                over.push(format!("{rel}: fn {name}, {n} lines"));
            }
        }
    }
    assert!(over.is_empty(), "over the bounds: {over:#?}");
}
