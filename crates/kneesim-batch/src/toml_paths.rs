//! Deep merge of TOML tables and assignment at dotted paths (internal helpers).

/// Copies every key of `src` into `dst`; where both hold a table, merges recursively.
pub(crate) fn deep_merge(dst: &mut toml::Table, src: &toml::Table) {
    for (k, v) in src {
        match (dst.get_mut(k), v) {
            (Some(toml::Value::Table(d)), toml::Value::Table(s)) => deep_merge(d, s),
            _ => {
                dst.insert(k.clone(), v.clone());
            }
        }
    }
}

/// Sets `value` at the dotted `path` (`drive.final_flexion_deg`), creating tables on the way;
/// errors if a segment on the way holds a non-table value.
pub(crate) fn set_path(
    table: &mut toml::Table,
    path: &str,
    value: toml::Value,
) -> Result<(), String> {
    let mut parts: Vec<&str> = path.split('.').collect();
    let last = parts
        .pop()
        .filter(|s| !s.is_empty())
        .ok_or_else(|| format!("empty key in `{path}`"))?;
    let mut t = table;
    for p in parts {
        if p.is_empty() {
            return Err(format!("empty key in `{path}`"));
        }
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = match entry {
            toml::Value::Table(sub) => sub,
            _ => return Err(format!("`{p}` in `{path}` is a value, not a table")),
        };
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// A value as it appears in run ids and tables: `15`, `0.003`, `true`, `load-driven`.
pub(crate) fn display_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

/// Total order of sweep values: numbers by value, then booleans, strings, anything else.
pub(crate) fn value_order(a: &toml::Value, b: &toml::Value) -> std::cmp::Ordering {
    fn rank(v: &toml::Value) -> (u8, f64) {
        match v {
            toml::Value::Integer(i) => (0, *i as f64),
            toml::Value::Float(f) => (0, *f),
            toml::Value::Boolean(b) => (1, f64::from(u8::from(*b))),
            toml::Value::String(_) => (2, 0.0),
            _ => (3, 0.0),
        }
    }
    let (ra, va) = rank(a);
    let (rb, vb) = rank(b);
    ra.cmp(&rb)
        .then(va.total_cmp(&vb))
        .then_with(|| display_value(a).cmp(&display_value(b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_and_sets() {
        let mut a: toml::Table =
            toml::from_str("x = 1\n[drive]\nmode = \"controlled\"\nsettle_s = 0.15\n").unwrap();
        let b: toml::Table = toml::from_str("[drive]\nsettle_s = 0.05\n").unwrap();
        deep_merge(&mut a, &b);
        set_path(&mut a, "drive.final_flexion_deg", toml::Value::Float(40.0)).unwrap();
        set_path(&mut a, "solver.dt_s", toml::Value::Float(1e-4)).unwrap();
        assert_eq!(a["drive"]["mode"].as_str(), Some("controlled"));
        assert_eq!(a["drive"]["settle_s"].as_float(), Some(0.05));
        assert_eq!(a["drive"]["final_flexion_deg"].as_float(), Some(40.0));
        assert_eq!(a["solver"]["dt_s"].as_float(), Some(1e-4));
        assert!(set_path(&mut a, "x.y", toml::Value::Integer(2)).is_err());
        assert!(set_path(&mut a, "a..b", toml::Value::Integer(2)).is_err());
    }

    #[test]
    fn orders_numbers_by_value() {
        let mut v = [
            toml::Value::Integer(83),
            toml::Value::Float(15.5),
            toml::Value::Integer(40),
        ];
        v.sort_by(value_order);
        assert_eq!(
            v.iter().map(display_value).collect::<Vec<_>>(),
            ["15.5", "40", "83"]
        );
    }
}
