//! [`split_wall_clock`]: keeps wall-clock times out of the reproducible outputs.

/// Keys of a simulation summary (`kneesim_squat::RunSummary`) that hold wall-clock times (s),
/// which differ from run to run.
pub const WALL_CLOCK_KEYS: [&str; 2] = ["wall_time_s", "seating_time_s"];

/// Removes the [`WALL_CLOCK_KEYS`] from a JSON object and returns them as their own object
/// (`timing.json`), so that what remains (`summary.json`) is byte-identical across runs on the
/// same inputs. Non-objects are returned unchanged with an empty timing object.
pub fn split_wall_clock(mut summary: serde_json::Value) -> (serde_json::Value, serde_json::Value) {
    let mut timing = serde_json::Map::new();
    if let Some(obj) = summary.as_object_mut() {
        for k in WALL_CLOCK_KEYS {
            if let Some(v) = obj.remove(k) {
                timing.insert(k.to_string(), v);
            }
        }
    }
    (summary, serde_json::Value::Object(timing))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_clock_fields_move_and_the_rest_stays() {
        let v = serde_json::json!({"steps": 10, "wall_time_s": 1.5, "seating_time_s": 0.2});
        let (rest, timing) = split_wall_clock(v);
        assert_eq!(rest, serde_json::json!({"steps": 10}));
        assert_eq!(
            timing,
            serde_json::json!({"wall_time_s": 1.5, "seating_time_s": 0.2})
        );
        let (rest, timing) = split_wall_clock(serde_json::json!(3));
        assert_eq!(
            (rest, timing),
            (serde_json::json!(3), serde_json::json!({}))
        );
    }
}
