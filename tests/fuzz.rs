//! A bounded fuzz pass over the case parser and the record readers: random and mutated inputs
//! must give Ok or a clear error, never a panic, a hang or a huge allocation. The hand-picked
//! inputs in tests/fuzz_corpus run first. `PROPTEST_CASES` sets the number of random cases
//! (default 5000 per property here).

use proptest::prelude::*;
use sloshsph::case::Case;
use sloshsph::records::{Units, parse_at2, parse_csv, parse_knet};

const PAPER: &str = include_str!("../cases/ono2007-sloshing.toml");
const AT2: &str = include_str!("data/small.AT2");
const KNET: &str = include_str!("data/small.NS");
const CSV: &str = include_str!("data/small.csv");

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(5000)
}

fn all_readers(text: &str) {
    let _ = Case::from_text("fuzz.toml", text, &[]);
    let _ = parse_csv("fuzz.csv", text, None, Units::G);
    let _ = parse_csv("fuzz.csv", text, Some("2"), Units::Gal);
    let _ = parse_at2("fuzz.AT2", text);
    let _ = parse_knet("fuzz.NS", text);
}

#[test]
fn corpus_gives_errors_not_panics() {
    let mut n = 0;
    for e in std::fs::read_dir("tests/fuzz_corpus").unwrap() {
        let path = e.unwrap().path();
        let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
        all_readers(&text);
        // Each corpus case is malformed or out of bounds: the reader for its kind refuses it.
        match path.extension().and_then(|x| x.to_str()) {
            Some("toml") => assert!(Case::from_text("c.toml", &text, &[]).is_err(), "{}", path.display()),
            Some("AT2") => assert!(parse_at2("c.AT2", &text).is_err(), "{}", path.display()),
            Some("NS") => assert!(parse_knet("c.NS", &text).is_err(), "{}", path.display()),
            Some("csv") => assert!(parse_csv("c.csv", &text, None, Units::G).is_err(), "{}", path.display()),
            _ => {}
        }
        n += 1;
    }
    assert!(n >= 7);
}

/// Mutations of a valid file: a line deleted, duplicated or replaced, a byte range replaced.
fn mutated(base: &'static str) -> impl Strategy<Value = String> {
    let lines: Vec<&'static str> = base.lines().collect();
    let nl = lines.len();
    (0..nl, 0..4u8, "[ -~]{0,24}", 0..base.len(), 0..16usize).prop_map(move |(k, op, junk, at, len)| match op {
        0 => lines.iter().enumerate().filter(|(i, _)| *i != k).map(|(_, l)| *l).collect::<Vec<_>>().join("\n"),
        1 => {
            let mut v = lines.clone();
            v.insert(k, lines[k]);
            v.join("\n")
        }
        2 => {
            let mut v: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
            v[k] = junk;
            v.join("\n")
        }
        _ => {
            let mut s = base.to_string();
            let a = (0..=at.min(s.len())).rev().find(|&i| s.is_char_boundary(i)).unwrap_or(0);
            let b = (a + len).min(s.len());
            let b = (b..=s.len()).find(|&i| s.is_char_boundary(i)).unwrap_or(s.len());
            s.replace_range(a..b, &junk);
            s
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in "\\PC{0,400}") {
        all_readers(&text);
    }

    #[test]
    fn mutated_case_files_never_panic(text in mutated(PAPER)) {
        let _ = Case::from_text("fuzz.toml", &text, &[]);
        let _ = Case::from_text("fuzz.toml", &text, &["time.end=1.0".into(), "tank.x.y=2".into()]);
    }

    #[test]
    fn mutated_records_never_panic(a in mutated(AT2), k in mutated(KNET), c in mutated(CSV)) {
        let _ = parse_at2("fuzz.AT2", &a);
        let _ = parse_knet("fuzz.NS", &k);
        let _ = parse_csv("fuzz.csv", &c, Some("acc_g"), Units::G);
    }

    #[test]
    fn overrides_never_panic(key in "[a-z_.]{0,20}", value in "[ -~]{0,20}") {
        let _ = Case::from_text("fuzz.toml", PAPER, &[format!("{key}={value}"), key.clone()]);
    }
}
