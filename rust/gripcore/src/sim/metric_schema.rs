//! What each metric of [`super::metrics::Metrics`] is: its name (as the bindings report
//! it), unit, shape and description, written once here so that tables, files and plots
//! read them from the core.

/// One metric's description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricSpec {
    /// The metric's name, as in the bindings' metrics dict.
    pub name: &'static str,
    /// Its unit (`""` for a flag).
    pub unit: &'static str,
    /// One value per axis (`true`) or one for the run.
    pub per_axis: bool,
    /// Meaningful only for a law with an NN (the critic); reported for every law.
    pub nn_only: bool,
    /// One line on what it measures.
    pub description: &'static str,
}

const fn spec(
    name: &'static str,
    unit: &'static str,
    per_axis: bool,
    description: &'static str,
) -> MetricSpec {
    MetricSpec {
        name,
        unit,
        per_axis,
        nn_only: false,
        description,
    }
}

/// Every metric, in the order the bindings report them.
pub const METRICS: [MetricSpec; 11] = [
    spec(
        "rms_tracking_error",
        "m",
        false,
        "RMS of e = q - q_d over all steps and axes",
    ),
    spec("max_tracking_error", "m", false, "largest |e| over the run"),
    spec(
        "max_tracking_error_after_1s",
        "m",
        false,
        "largest |e| for t >= 1 s; NaN for a run that ends before 1 s",
    ),
    spec(
        "settling_time",
        "s",
        false,
        "time after which max |e| stays within the settling band (inf: never)",
    ),
    spec(
        "settling_band",
        "m",
        false,
        "the settling band: 2 % of the longest path",
    ),
    spec(
        "contact_time",
        "s",
        true,
        "first time the axis's force sensor read contact (inf: never)",
    ),
    spec(
        "contact_made",
        "",
        true,
        "whether the axis ever made contact",
    ),
    spec(
        "final_force_error",
        "N",
        true,
        "lambda_d - lambda at the end",
    ),
    spec(
        "force_overshoot",
        "N",
        true,
        "largest lambda - lambda_d over the run, clipped at 0",
    ),
    spec(
        "max_penetration",
        "m",
        false,
        "largest penetration into the object over all axes",
    ),
    MetricSpec {
        nn_only: true,
        ..spec(
            "rms_nn_error",
            "N",
            false,
            "RMS of f(h) - f_hat over all steps and axes (the NN's approximation error)",
        )
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_flags_have_no_unit() {
        for (i, a) in METRICS.iter().enumerate() {
            assert!(METRICS.iter().skip(i + 1).all(|b| b.name != a.name));
            assert_eq!(a.unit.is_empty(), a.name == "contact_made");
        }
    }
}
