//! The benchmarks crate's layering, read from its sources: every file's `crate::`, `super::`
//! and `self::` paths are resolved to the file that defines the module they name, and the
//! resulting graph of files must have no circle, and every edge must point down the layers
//! (ARCHITECTURE.md, "Layers of the benchmarks crate"):
//!
//! ```text
//! output, errors, dataset_dir   where commands write, error types, a dataset folder's format
//! vocabulary          a trajectory record, an evaluation, a split, what a method is
//! data                the records' sources: simulated datasets, dataset folders on disk
//! methods             one file per method family: its rows, run, navigate, fit and fit format
//! registry            the list of the methods' rows and of the metrics
//! experiments, sweep, import, export   the study, the sweep engine, the import of real logs
//! cli                 the argument types
//! commands            one thin file per subcommand
//! ```
//!
//! Code under a file's `#[cfg(test)]` is left out: a test may reach across layers. Run with
//! `--nocapture` to print the graph.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The layer of a top-level module (higher stands on lower).
fn layer(top: &str) -> Option<usize> {
    Some(match top {
        "errors" | "output" | "dataset_dir" => 0,
        "vocabulary" => 1,
        "data" => 2,
        "methods" => 3,
        "registry" => 4,
        "experiments" | "sweep" | "import" | "export" => 5,
        "cli" => 6,
        "commands" => 7,
        _ => return None,
    })
}

/// Every `.rs` file under `dir`.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a source file (`a/b.rs` and `a/b/mod.rs` are `a::b`).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut m: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if m.last().is_some_and(|l| l == "mod" || l == "lib") {
        m.pop();
    }
    m
}

/// The code of a file without comments and without its `#[cfg(test)]` tail.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            break;
        }
        if t.starts_with("//") {
            continue;
        }
        out.push_str(line.split(" // ").next().unwrap_or(""));
        out.push('\n');
    }
    out
}

/// The module paths a file's code names: `crate::a::b::{c, d::e}` gives `a::b::c` and
/// `a::b::d::e`; `super::` and `self::` are resolved against `here`.
fn paths_named(code: &str, here: &[String]) -> Vec<Vec<String>> {
    let bytes = code.as_bytes();
    let mut found = Vec::new();
    let ident = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut k = 0;
    while k < bytes.len() {
        if !code.is_char_boundary(k) {
            k += 1;
            continue;
        }
        let rest = &code[k..];
        let start = ["crate::", "super::", "self::"]
            .iter()
            .find(|p| rest.starts_with(**p) && (k == 0 || !ident(bytes[k - 1])));
        let Some(start) = start else {
            k += 1;
            continue;
        };
        // the base module of the path
        let mut base: Vec<String> = match *start {
            "crate::" => Vec::new(),
            "self::" => here.to_vec(),
            _ => {
                // `super` of a file module `a::b` (a/b.rs) is `a`; of a/b/mod.rs also `a`
                let mut b = here.to_vec();
                b.pop();
                b
            }
        };
        let mut j = k + start.len();
        while code[j..].starts_with("super::") {
            base.pop();
            j += "super::".len();
        }
        let (prefix, end) = segments(code, j, &base);
        if code[end..].starts_with("::{") || code[end..].starts_with('{') {
            let open = code[end..].find('{').unwrap() + end;
            let close = matching(code, open);
            for item in split_top(&code[open + 1..close]) {
                let (p, _) = segments(item.trim(), 0, &prefix);
                found.push(p);
            }
            k = close;
        } else {
            found.push(prefix);
            k = end;
        }
    }
    found
}

/// The lowercase segments of a path from byte `j` on (module names), appended to `base`;
/// and the byte after them.
fn segments(code: &str, mut j: usize, base: &[String]) -> (Vec<String>, usize) {
    let mut path = base.to_vec();
    loop {
        let seg: String = code[j..]
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || *c == '_')
            .collect();
        if seg.is_empty() {
            break;
        }
        let after = j + seg.len();
        path.push(seg);
        if code[after..].starts_with("::")
            && code[after + 2..]
                .chars()
                .next()
                .is_some_and(|c| c.is_ascii_lowercase())
        {
            j = after + 2;
        } else {
            j = after;
            break;
        }
    }
    (path, j)
}

/// The index of the brace closing the one at `open`.
fn matching(code: &str, open: usize) -> usize {
    let mut depth = 0;
    for (i, c) in code[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return open + i;
                }
            }
            _ => {}
        }
    }
    code.len()
}

/// Items of a `{a, b::{c, d}}` group at its top level.
fn split_top(group: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut depth, mut from) = (0, 0);
    for (i, c) in group.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                out.push(&group[from..i]);
                from = i + 1;
            }
            _ => {}
        }
    }
    out.push(&group[from..]);
    out
}

/// The file module that defines the longest prefix of `path`.
fn resolve(path: &[String], modules: &BTreeMap<Vec<String>, String>) -> Option<String> {
    (0..=path.len())
        .rev()
        .find_map(|n| modules.get(&path[..n]).cloned())
}

/// The import graph: file -> files it names.
fn graph() -> BTreeMap<String, Vec<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    files(&src, &mut all);
    all.retain(|f| !f.ends_with("main.rs"));
    let modules: BTreeMap<Vec<String>, String> = all
        .iter()
        .map(|f| (module_of(&src, f), module_of(&src, f).join("::")))
        .collect();
    let mut g = BTreeMap::new();
    for f in &all {
        let here = module_of(&src, f);
        let name = here.join("::");
        let code = code_of(&std::fs::read_to_string(f).unwrap());
        let mut to: Vec<String> = paths_named(&code, &here)
            .iter()
            .filter_map(|p| resolve(p, &modules))
            .filter(|t| *t != name && !t.is_empty())
            .collect();
        to.sort();
        to.dedup();
        g.insert(name, to);
    }
    g
}

/// The strongly connected components of more than one file (Tarjan).
fn circles(g: &BTreeMap<String, Vec<String>>) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a BTreeMap<String, Vec<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: std::collections::BTreeSet<&'a str>,
        next: usize,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a str) {
        t.index.insert(v, t.next);
        t.low.insert(v, t.next);
        t.next += 1;
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g.get(v).map(|x| x.as_slice()).unwrap_or(&[]) {
            let w = w.as_str();
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut c = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                c.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if c.len() > 1 {
                c.sort();
                t.out.push(c);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: Default::default(),
        next: 0,
        out: Vec::new(),
    };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            visit(&mut t, v);
        }
    }
    t.out
}

#[test]
fn the_reader_resolves_groups_super_and_nested_paths() {
    let here: Vec<String> = vec!["methods".into(), "morpi".into()];
    let p = paths_named(
        "use crate::vocabulary::{record::TrajectoryRecord, Split};\nuse super::fit::store;\nlet x = crate::data::disk::records(1);",
        &here,
    );
    let s: Vec<String> = p.iter().map(|v| v.join("::")).collect();
    assert_eq!(
        s,
        [
            "vocabulary::record",
            "vocabulary",
            "methods::fit::store",
            "data::disk::records"
        ]
    );
    let g: BTreeMap<String, Vec<String>> = [
        ("a".to_string(), vec!["b".to_string()]),
        ("b".into(), vec!["c".into()]),
        ("c".into(), vec!["a".into()]),
        ("d".into(), vec!["a".into()]),
    ]
    .into_iter()
    .collect();
    assert_eq!(circles(&g), [vec!["a", "b", "c"]]);
}

#[test]
fn the_benchmarks_crate_has_no_import_circle_and_imports_only_downward() {
    let g = graph();
    for (f, to) in &g {
        println!("{f} -> {}", to.join(", "));
    }
    let c = circles(&g);
    assert!(c.is_empty(), "import circles among files: {c:?}");
    let top = |m: &str| m.split("::").next().unwrap_or("").to_string();
    let mut upward = Vec::new();
    for (f, to) in &g {
        let Some(lf) = layer(&top(f)) else { continue };
        for t in to {
            if let Some(lt) = layer(&top(t)) {
                if lt > lf {
                    upward.push(format!("{f} -> {t}"));
                }
            }
        }
    }
    assert!(
        upward.is_empty(),
        "imports that point up the layers: {upward:?}"
    );
    for m in g.keys() {
        assert!(
            m.is_empty() || layer(&top(m)).is_some(),
            "module {m} has no layer: add it to `layer` and to ARCHITECTURE.md"
        );
    }
}
