//! The generator of `hints.rs`, the built-in steady warm starts of the default
//! configuration (example `free_studies write-steady-hints` writes it; test
//! `the_builtin_hints_are_reproduced` checks the checked-in table against it).

use std::fmt::Write as _;

use super::{line_of, Attempt, FreeError, FreeModel, Mode, Problem, Strategy};
use crate::model::ContactState;

impl FreeModel {
    /// The source text of `hints.rs`: steady states at Pe0 = 1.5, 2, …, 25 along a
    /// warm chain from the circle's limit (Pe0 = 1.2), each with its line, offset and
    /// pinned angle. The chain's first state is reached by continuation from the
    /// circle, not from the table being rewritten, so the text does not depend on it.
    /// The hints only start solves (every answer is solved and accepted as without
    /// them): a stale table costs time, never accuracy.
    #[doc(hidden)]
    pub fn steady_hints_source(&self) -> Result<String, FreeError> {
        let mut out = String::from(
            "//! Built-in warm starts of the free-line model's default configuration: steady\n\
             //! states at Pe0 = 1.5, 2, …, 25, written by `FreeModel::steady_hints_source`\n\
             //! (example `free_studies write-steady-hints`; a warm chain from the circle's\n\
             //! limit). A cold steady solve starts from the nearest one instead of continuing\n\
             //! from the circle; its answer is solved and accepted exactly as without it\n\
             //! (test `builtin_hints_do_not_change_answers`).\n\n\
             /// One steady state: Pe0, ā_s, θ_d, the free arc's node values, the offset and the\n\
             /// dense check's pinned angle number.\n\
             pub(super) type SteadyHint = (f64, f64, f64, [f64; 16], f64, usize);\n\n\
             #[rustfmt::skip]\n\
             pub(super) const STEADY_HINTS: &[SteadyHint] = &[\n",
        );
        let at = |p: f64| Problem::Steady { pe0: p };
        let start = self.near_circle_guess(1.0, 0.0, 1.2);
        let mut prev: ContactState = self
            .continuation(at, 1.2, 1.25, start, 1.0, Mode::FULL)
            .map_err(|failure| FreeError::NotFound {
                pe0: 1.25,
                abar: None,
                attempts: vec![Attempt {
                    strategy: Strategy::FromCircle,
                    failure,
                }],
            })?;
        for i in 1..=95 {
            let pe = 1.25 + 0.25 * i as f64;
            let s = self.steady_from(pe, Some(&prev))?;
            if i % 2 == 1 {
                let line = line_of(&s);
                let arc: Vec<String> = line.arc_values().iter().map(|v| format!("{v:?}")).collect();
                // (a state without a pinned angle would be a hint without its pin;
                // every state of the default chain has one)
                let solution = s.free.as_ref();
                let pin = solution
                    .and_then(|f| f.pinned_angle())
                    .map_or("0".to_string(), |p| p.to_string());
                writeln!(
                    out,
                    "    ({pe:?}, {:?}, {:?}, [{}], {:?}, {pin}),",
                    s.abar,
                    line.detachment_angle(),
                    arc.join(", "),
                    solution.map_or(0.0, |f| f.offset),
                )
                .expect("writing to a string");
            }
            prev = s;
        }
        out.push_str("];\n");
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FreeConfig;

    /// The built-in steady hints are what their generator writes, to 1e-7 in
    /// every number (measured: 4e-10 in ā_s, 8e-9 in θ_d and the nodes, 6e-8 in the
    /// offset), the pinned angles exactly (regenerate the table with the example
    /// `free_studies write-steady-hints`).
    #[test]
    fn the_builtin_hints_are_reproduced() {
        let numbers = |text: &str| -> Vec<f64> {
            text.lines()
                .filter(|l| l.starts_with("    ("))
                .flat_map(|l| {
                    l.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
                        .filter(|t| !t.is_empty())
                        .map(|t| t.parse::<f64>().unwrap())
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        let m = FreeModel::new(FreeConfig::default()).unwrap();
        let generated = numbers(&m.steady_hints_source().unwrap());
        let table = numbers(include_str!("hints.rs"));
        assert_eq!(generated.len(), table.len());
        assert_eq!(table.len(), 48 * 21);
        for (g, t) in generated.iter().zip(&table) {
            assert!((g - t).abs() <= 1e-7, "{g} against {t}");
        }
    }
}
