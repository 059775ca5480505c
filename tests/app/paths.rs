//! Every repository path that the README, docs/ and the comments of the sources, tests, shaders,
//! manifests and scripts name exists; every section a reference names (`docs/gpu.md, "Memory"`)
//! is a heading or a bold lead of that file; every Markdown link and its anchor lead somewhere.
//! The docs cite the repository, and this keeps them true when files move.

use std::path::{Path, PathBuf};

/// The folders whose paths are checked: a path is one of these, then anything a file or folder
/// name holds, up to a space, a quote, a bracket or a comma outside braces.
const TOPS: [&str; 7] = ["src/", "tests/", "docs/", "shaders/", "cases/", "scripts/", "crates/"];

/// Paths named on purpose although they are not in the repository, each with the reason. Output
/// folders a user creates (`runs/…`) start with no folder of `TOPS`, so they need no entry.
const NOT_IN_THE_REPOSITORY: &[(&str, &str)] = &[];

/// The folders under `tests/` that hold inputs, not prose.
const INPUT_FOLDERS: [&str; 2] = ["tests/fuzz_corpus", "tests/data"];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The files checked: the README, the root manifest, CI, and under docs/, src/, tests/,
/// shaders/, crates/ and scripts/ every Markdown, Rust, WGSL, TOML, Python and shell file.
fn checked_files() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md"), root().join("Cargo.toml"), root().join(".ci/run")];
    for top in ["docs", "src", "tests", "shaders", "crates", "scripts"] {
        walk(&root().join(top), &mut files);
    }
    files
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        if INPUT_FOLDERS.iter().any(|f| path == root().join(f)) {
            continue;
        } else if path.is_dir() {
            walk(&path, files);
        } else if path.extension().is_some_and(|x| ["md", "rs", "wgsl", "toml", "py", "sh"].iter().any(|k| x == *k)) {
            files.push(path);
        }
    }
}

/// The text of `file` whose paths are checked: for Rust and WGSL the comments only (string
/// literals in tests name missing files on purpose), one line of comment per line of source;
/// for every other file all of it.
fn prose(file: &Path, text: &str) -> String {
    if file.extension().is_some_and(|x| x == "rs" || x == "wgsl") { comments(text) } else { text.to_string() }
}

/// The comments of Rust or WGSL source, the `//`, `///`, `//!` and `/* */` markers left out.
fn comments(src: &str) -> String {
    #[derive(PartialEq, Clone, Copy)]
    enum In {
        Code,
        Str,
        Line,
        Block,
    }
    let chars: Vec<char> = src.chars().collect();
    let (mut out, mut state, mut i) = (String::new(), In::Code, 0);
    while i < chars.len() {
        let (c, next) = (chars[i], chars.get(i + 1).copied());
        match state {
            In::Code if c == '/' && next == Some('/') => (state, i) = (In::Line, i + 2),
            In::Code if c == '/' && next == Some('*') => (state, i) = (In::Block, i + 2),
            In::Code if c == 'r' && matches!(next, Some('"' | '#')) && (i == 0 || !is_ident(chars[i - 1])) => {
                i = past_raw_string(&chars, i + 1);
            }
            In::Code if c == '"' => (state, i) = (In::Str, i + 1),
            // A char literal of a quote ('"') opens no string.
            In::Code if c == '\'' && chars.get(i + 2) == Some(&'\'') => i += 3,
            In::Code if c == '\'' && next == Some('\\') && chars.get(i + 3) == Some(&'\'') => i += 4,
            In::Str if c == '\\' => i += 2,
            In::Str if c == '"' => (state, i) = (In::Code, i + 1),
            In::Block if c == '*' && next == Some('/') => (state, i) = (In::Code, i + 2),
            In::Line if c == '\n' => (state, i) = (In::Code, i + 1),
            In::Line | In::Block => {
                out.push(c);
                i += 1;
            }
            _ => i += 1,
        }
        if c == '\n' && state != In::Block {
            out.push('\n');
        }
    }
    out.lines().map(|l| l.trim_start_matches(['/', '!']).trim()).collect::<Vec<_>>().join("\n")
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// The index past the raw string whose `#`s or opening quote start at `i`, or `i` when there is
/// none (an `r` followed by `#` that opens no string).
fn past_raw_string(chars: &[char], i: usize) -> usize {
    let hashes = chars[i..].iter().take_while(|c| **c == '#').count();
    if chars.get(i + hashes) != Some(&'"') {
        return i;
    }
    let close: Vec<char> = std::iter::once('"').chain(std::iter::repeat_n('#', hashes)).collect();
    let body = i + hashes + 1;
    (body..chars.len()).find(|&j| chars[j..].starts_with(&close)).map_or(chars.len(), |j| j + close.len())
}

fn path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || "_./-*+@".contains(c)
}

/// The paths `text` names, each with the byte offset just past it.
fn paths(text: &str) -> Vec<(String, usize)> {
    let mut found = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let before = text[..i].chars().next_back();
        if before.is_some_and(|c| path_char(c) || c == '<' || c == '{')
            || !TOPS.iter().any(|t| text[i..].starts_with(t))
        {
            i += text[i..].chars().next().map_or(1, char::len_utf8);
            continue;
        }
        let end = path_end(text, i);
        found.push((text[i..end].trim_end_matches(['.', ':']).to_string(), end));
        i = end;
    }
    found
}

/// Where the path that starts at `start` ends: path characters, and placeholders `<…>` and
/// `{…}` (which may hold spaces and commas).
fn path_end(text: &str, start: usize) -> usize {
    let mut chars = text[start..].char_indices().peekable();
    let mut closing = None;
    while let Some(&(k, c)) = chars.peek() {
        match (closing, c) {
            (Some(close), _) if c == close => closing = None,
            (Some(_), '\n' | '`') => return start + k,
            (Some(_), _) => {}
            (None, '<') => closing = Some('>'),
            (None, '{') => closing = Some('}'),
            (None, _) if path_char(c) => {}
            (None, _) => return start + k,
        }
        chars.next();
    }
    text.len()
}

/// Whether a file or folder of the repository matches `path`, where a placeholder (`<name>`,
/// `{a,b}`, `*`, or a word of three or more capitals such as `NNNNNN`) stands for any text.
fn exists(path: &str) -> bool {
    if root().join(path).exists() {
        return true;
    }
    let mut here = vec![root().to_path_buf()];
    for segment in path.split('/').filter(|s| !s.is_empty()) {
        let pattern = placeholders_to_wildcards(segment);
        here = here
            .iter()
            .filter_map(|dir| std::fs::read_dir(dir).ok())
            .flatten()
            .map(|e| e.unwrap().path())
            .filter(|p| p.file_name().is_some_and(|n| glob(&pattern, &n.to_string_lossy())))
            .collect();
    }
    !here.is_empty()
}

/// `segment` with each placeholder replaced by `*`.
fn placeholders_to_wildcards(segment: &str) -> String {
    let (mut out, mut capitals, mut closing) = (String::new(), String::new(), None);
    for c in segment.chars() {
        if closing.is_some_and(|close| c == close) {
            closing = None;
        } else if closing.is_some() || c.is_ascii_uppercase() {
            capitals.extend(closing.is_none().then_some(c));
        } else {
            out.push_str(if capitals.len() >= 3 { "*" } else { capitals.as_str() });
            capitals.clear();
            match c {
                '<' => closing = Some('>'),
                '{' => closing = Some('}'),
                _ => {}
            }
            out.push(if closing.is_some() { '*' } else { c });
        }
    }
    out + if capitals.len() >= 3 { "*" } else { capitals.as_str() }
}

/// Whether `name` matches `pattern`, whose `*` stands for any text.
fn glob(pattern: &str, name: &str) -> bool {
    match pattern.split_once('*') {
        None => pattern == name,
        Some((head, tail)) => {
            name.starts_with(head)
                && (head.len()..=name.len()).filter(|&k| name.is_char_boundary(k)).any(|k| glob(tail, &name[k..]))
        }
    }
}

/// The headings of a Markdown file (outside fenced code) and its bold leads (`**…**`), as the
/// titles a reference may name.
fn titles(md: &str) -> Vec<String> {
    let mut titles = headings(md);
    titles.extend(md.split("**").skip(1).step_by(2).map(str::to_string));
    titles
}

/// A heading's anchor as GitHub makes it: lower case, spaces to hyphens, punctuation dropped.
fn anchor(heading: &str) -> String {
    heading
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || matches!(c, ' ' | '-' | '_'))
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The headings of a Markdown file, outside fenced code.
fn headings(md: &str) -> Vec<String> {
    let mut fenced = false;
    md.lines()
        .filter(|l| {
            fenced ^= l.trim_start().starts_with("```");
            !fenced && l.starts_with('#') && l.trim_start_matches('#').starts_with(' ')
        })
        .map(|l| l.trim_start_matches('#').trim().to_string())
        .collect()
}

/// Lower case, backticks out, runs of white space as one space.
fn normal(title: &str) -> String {
    title.replace('`', "").to_lowercase().split_whitespace().collect::<Vec<_>>().join(" ")
}

/// The title a reference names right after a Markdown path (`docs/gpu.md, "Memory"` or
/// `docs/gpu.md ("Memory")`), if any.
fn title_after(rest: &str) -> Option<&str> {
    let rest = rest.strip_prefix([',', ':']).unwrap_or(rest);
    let rest = rest.trim_start_matches([' ', '\n']);
    let rest = rest.strip_prefix('(').unwrap_or(rest);
    let title = rest.strip_prefix('"')?;
    let end = title.find('"')?;
    (end <= 100).then(|| &title[..end])
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn relative(path: &Path) -> String {
    path.strip_prefix(root()).unwrap_or(path).display().to_string()
}

#[test]
fn every_path_a_doc_or_comment_names_exists() {
    let mut missing = Vec::new();
    for file in checked_files() {
        let text = prose(&file, &read(&file));
        let mut named = paths(&text);
        // The README is named by itself, not under a folder of TOPS.
        named.extend(text.match_indices("README.md").map(|(k, m)| (m.to_string(), k + m.len())));
        for (path, end) in named {
            if NOT_IN_THE_REPOSITORY.iter().any(|(p, _)| *p == path) {
                continue;
            }
            if !exists(&path) {
                missing.push(format!("{}: {path}", relative(&file)));
                continue;
            }
            let title = if path.ends_with(".md") { title_after(&text[end..]) } else { None };
            if let Some(title) = title
                && !titles(&read(&root().join(&path))).iter().any(|t| normal(t).contains(&normal(title)))
            {
                missing.push(format!("{}: {path}, section \"{title}\"", relative(&file)));
            }
        }
    }
    assert!(missing.is_empty(), "paths and sections named that do not exist:\n{}", missing.join("\n"));
}

#[test]
fn every_markdown_link_and_anchor_leads_somewhere() {
    let mut broken = Vec::new();
    for file in checked_files().into_iter().filter(|f| f.extension().is_some_and(|x| x == "md")) {
        let text = read(&file);
        for link in text.split("](").skip(1).filter_map(|rest| rest.split_once(')').map(|(l, _)| l)) {
            if link.contains("://") || link.starts_with("mailto:") || link.contains(char::is_whitespace) {
                continue;
            }
            let (target, fragment) = link.split_once('#').unwrap_or((link, ""));
            let target = if target.is_empty() { file.clone() } else { file.parent().unwrap().join(target) };
            if !target.exists() {
                broken.push(format!("{}: {link}", relative(&file)));
            } else if !fragment.is_empty()
                && target.extension().is_some_and(|x| x == "md")
                && !headings(&read(&target)).iter().any(|h| anchor(h) == fragment)
            {
                broken.push(format!("{}: {link} (no such heading)", relative(&file)));
            }
        }
    }
    assert!(broken.is_empty(), "links that lead nowhere:\n{}", broken.join("\n"));
}

/// The path check itself: what counts as a path, a placeholder and a comment.
#[test]
fn the_path_check_reads_paths_placeholders_and_comments() {
    let named: Vec<String> = paths("see `src/core/passes/<shader name>.rs`, (docs/gpu.md) and src/app/x.rs.\n")
        .into_iter()
        .map(|(p, _)| p)
        .collect();
    assert_eq!(named, ["src/core/passes/<shader name>.rs", "docs/gpu.md", "src/app/x.rs"]);
    assert!(paths("../shared/peers/bench.sh and $OUT/docs/x.md and runs/a/b.csv").is_empty());
    assert!(exists("shaders/<name>.wgsl") && exists("shaders/shared/{params,kernel}.wgsl"));
    assert!(exists("docs/figures/ono2007-sloshing/") && exists("cases/records/*.AT2"));
    assert!(!exists("src/core/passes/<name>.wgsl"), "no shader lies beside the twins");
    assert!(!exists("src/engine/gpu/context.rs"));
    let src =
        "let a = \"src/nowhere.rs\"; // names src/app/cli.rs\n/// and `tests/x.rs`\nlet q = '\"'; // tests/y.rs\n";
    assert_eq!(comments(src), "names src/app/cli.rs\nand `tests/x.rs`\ntests/y.rs");
    assert_eq!(title_after(", \"Memory\") and"), Some("Memory"));
    assert_eq!(title_after(" (\"3-D tanks\"), the"), Some("3-D tanks"));
    assert_eq!(anchor("The δ-SPH scheme on the paper's tank"), "the-δ-sph-scheme-on-the-papers-tank");
}
