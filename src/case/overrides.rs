//! `--set KEY=VALUE`: one override applied to the case's TOML table.

/// Applies one `a.b.c=VALUE` override to a TOML table. VALUE is read as a TOML value, or as a
/// string when it is not one (so `--set output.directory=runs/x` works unquoted).
pub(crate) fn apply_override(table: &mut toml::Table, spec: &str) -> Result<(), (String, String)> {
    let (key, value) = spec
        .split_once('=')
        .ok_or_else(|| (String::new(), "an override must look like KEY=VALUE, e.g. time.end=3.0".to_string()))?;
    let key = key.trim();
    let value = value.trim();
    if key.is_empty() {
        return Err((String::new(), "the key before `=` is empty".into()));
    }
    // One override sets one key: a line break would smuggle a second assignment into the
    // TOML that is parsed (and `v = "x"\ngravity = 1` then drops it without a word).
    if spec.contains(['\n', '\r']) {
        return Err((
            key.to_string(),
            "contains a line break: one --set sets one key; give each key its own --set".into(),
        ));
    }
    let parsed: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {value}")) {
        Ok(mut t) => t.remove("v").expect("the key just written"),
        // Digits TOML cannot hold are a number too large, not a string.
        Err(_) if is_integer(value) => {
            return Err((
                key.to_string(),
                format!(
                    "{} is too large for an integer (at most 9223372036854775807); a field that takes a real number may be given as one, e.g. {}",
                    crate::numbers::excerpt(value),
                    value.parse::<f64>().map_or("1e19".into(), crate::numbers::short)
                ),
            ));
        }
        Err(_) => toml::Value::String(value.to_string()),
    };
    let parts: Vec<&str> = key.split('.').collect();
    let mut cur = table;
    for p in &parts[..parts.len() - 1] {
        let entry = cur.entry(p.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        cur = entry
            .as_table_mut()
            .ok_or_else(|| (key.to_string(), format!("`{p}` is a value, not a table, so `{key}` cannot be set")))?;
    }
    cur.insert(parts[parts.len() - 1].to_string(), parsed);
    Ok(())
}

/// Whether `v` is written as an integer: an optional sign, then digits (underscores between).
fn is_integer(v: &str) -> bool {
    let digits = v.strip_prefix(['+', '-']).unwrap_or(v);
    !digits.is_empty()
        && digits.starts_with(|c: char| c.is_ascii_digit())
        && digits.chars().all(|c| c.is_ascii_digit() || c == '_')
}
