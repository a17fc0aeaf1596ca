//! [`split_wall_clock`]: keeps wall-clock times out of the reproducible outputs.

/// Keys of a simulation summary (`kneesim_squat::RunSummary`) that hold wall-clock times (s),
/// which differ from run to run.
const WALL_CLOCK_KEYS: [&str; 2] = ["wall_time_s", "seating_time_s"];

/// Removes the `WALL_CLOCK_KEYS` from a JSON object and returns them as their own object
/// (`timing.json`), so that what remains (`summary.json`) is byte-identical across runs on the
/// same inputs. The timing object also states the run's cost: `steps` (copied; it stays in the
/// summary too) and `us_per_step`, the simulation loop's wall time per step
/// (`wall_time_s · 10⁶ / steps`, µs; absent without steps). Non-objects are returned unchanged
/// with an empty timing object.
pub fn split_wall_clock(mut summary: serde_json::Value) -> (serde_json::Value, serde_json::Value) {
    let mut timing = serde_json::Map::new();
    if let Some(obj) = summary.as_object_mut() {
        for k in WALL_CLOCK_KEYS {
            if let Some(v) = obj.remove(k) {
                timing.insert(k.to_string(), v);
            }
        }
        let steps = obj.get("steps").and_then(serde_json::Value::as_u64);
        let wall_s = timing
            .get("wall_time_s")
            .and_then(serde_json::Value::as_f64);
        if let Some(steps) = steps {
            timing.insert("steps".into(), steps.into());
            if let (Some(wall_s), true) = (wall_s, steps > 0) {
                timing.insert("us_per_step".into(), (wall_s * 1e6 / steps as f64).into());
            }
        }
    }
    (summary, serde_json::Value::Object(timing))
}

/// The cost of a run from its timing object (see [`split_wall_clock`]), for a closing line:
/// `"8620 steps, 5571 µs per step"`; `None` without steps or wall time.
pub fn step_cost(timing: &serde_json::Value) -> Option<String> {
    let steps = timing.get("steps")?.as_u64()?;
    let us = timing.get("us_per_step")?.as_f64()?;
    Some(format!("{steps} steps, {us:.0} µs per step"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_clock_fields_move_and_the_rest_stays() {
        let v = serde_json::json!({"steps": 10, "wall_time_s": 1.5, "seating_time_s": 0.2});
        let (rest, timing) = split_wall_clock(v);
        assert_eq!(rest, serde_json::json!({"steps": 10}));
        // 1.5 s over 10 steps: 0.15 s = 150 000 µs per step.
        assert_eq!(
            timing,
            serde_json::json!({"wall_time_s": 1.5, "seating_time_s": 0.2, "steps": 10, "us_per_step": 150000.0})
        );
        assert_eq!(
            step_cost(&timing).as_deref(),
            Some("10 steps, 150000 µs per step")
        );
        // No steps taken: no cost per step, and no line.
        let (_, timing) = split_wall_clock(serde_json::json!({"steps": 0, "wall_time_s": 0.0}));
        assert_eq!(timing, serde_json::json!({"wall_time_s": 0.0, "steps": 0}));
        assert_eq!(step_cost(&timing), None);
        let (rest, timing) = split_wall_clock(serde_json::json!(3));
        assert_eq!(
            (rest, timing),
            (serde_json::json!(3), serde_json::json!({}))
        );
    }
}
