//! Golden values: the numbers printed in `docs/validation.md`, recomputed.
//!
//! The expected values below are literals copied from `docs/validation.md` (section 3,
//! "Steady sliding with the default criterion"; section 4, the full sensitivity table,
//! the linearised relaxation table and the SI Fig. 3 table). They were produced by the
//! example program; regenerate them with
//!
//! ```text
//! cargo run --release -p poroslide --example validation
//! ```
//!
//! and, if a change of the model is intended, update docs/validation.md and these
//! literals together. Each value is compared to the printed digits: the recomputed value
//! must round to the printed one, i.e. lie within half a unit of the last printed place.
//! Any drift of the model beyond that fails here.

use std::f64::consts::FRAC_PI_2;

use poroslide::{
    numerical::EdgeScope, physics::parameters::PDMA_A0_AT_200MN_M,
    physics::parameters::PDMA_TAU_AT_200MN_S,
};

use crate::validation_cases::{
    friction_peak, linearised_relaxation, model, transient, TransientFit, PE0_45,
};

/// `value` rounds to `printed` with `decimals` decimals: |value − printed| ≤ ½·10^−decimals
/// (plus 1e-12 relative for the binary representation of the printed literal).
#[track_caller]
fn assert_printed(what: &str, value: f64, printed: f64, decimals: i32) {
    let half = 0.5 * 10f64.powi(-decimals);
    assert!(
        value.is_finite() && (value - printed).abs() <= half * (1.0 + 1e-9) + 1e-12 * printed.abs(),
        "{what}: recomputed {value:.*} does not round to the printed {printed:.*} \
         (docs/validation.md)",
        decimals as usize + 3,
        decimals as usize
    );
}

/// docs/validation.md §3: Pe0, a_s/a0, ζ, Ft/F, I, A/A0, lift, elastic load.
#[rustfmt::skip]
#[allow(clippy::approx_constant)] // 1.57080 is the printed elastic load π/2 of a circle
const STEADY: [[f64; 8]; 9] = [
    [0.5,    1.00000, 1.00000, 0.3333, 0.26180, 1.00000, 0.00000, 1.57080],
    [1.0,    1.00000, 1.00000, 0.4714, 0.26180, 1.00000, 0.00000, 1.57080],
    [2.0,    0.99606, 0.99046, 0.6449, 0.25627, 0.98740, 0.02473, 1.54607],
    [3.0,    0.98798, 0.97978, 0.7485, 0.25032, 0.96623, 0.07466, 1.49614],
    [6.0,    0.94180, 0.93945, 0.8011, 0.22989, 0.86013, 0.33833, 1.23247],
    [PE0_45, 0.93827, 0.93680, 0.7972, 0.22866, 0.85254, 0.35695, 1.21385],
    [8.0,    0.90613, 0.91349, 0.7477, 0.21838, 0.78555, 0.51763, 1.05317],
    [10.0,   0.87332, 0.89051, 0.6847, 0.20921, 0.72093, 0.66500, 0.90580],
    [15.0,   0.80803, 0.84492, 0.5550, 0.19363, 0.60229, 0.91262, 0.65818],
];

#[test]
fn steady_table_of_validation_md_section_3() {
    // The 6.196 row is printed with Pe0 to 3 decimals.
    assert_printed("Pe0 at 45 µm/s", PE0_45, 6.196, 3);
    let m = model(0.01, EdgeScope::Contour);
    for row in STEADY {
        let pe = row[0];
        let s = m.steady(pe).unwrap();
        let cols = [
            ("a_s/a0", s.abar, 5),
            ("zeta", s.zeta, 5),
            ("Ft/F", s.friction_ratio.expect("SI friction"), 4),
            ("I", s.dissipation_integral.expect("SI dissipation"), 5),
            ("A/A0", s.area_ratio, 5),
            ("lift", s.lift, 5),
            ("elastic load", s.elastic_load, 5),
        ];
        for (k, (name, value, decimals)) in cols.into_iter().enumerate() {
            assert_printed(&format!("Pe0 = {pe}: {name}"), value, row[k + 1], decimals);
        }
        // Last column: lift + elastic − π/2, printed as rounding-level numbers.
        assert!(
            (s.lift + s.elastic_load - FRAC_PI_2).abs() < 1e-13,
            "Pe0 = {pe}"
        );
    }
}

/// docs/validation.md §4, full sensitivity table: edge band, axis scope?, ζ(Pe0 = 6),
/// a_s/a0 (6.2), a_s (6.2) µm, Pe0 of max Ft/F, max Ft/F, τ a_s²/a0² / s.
#[rustfmt::skip]
const SENSITIVITY: [(f64, EdgeScope, [f64; 6]); 6] = [
    (0.005, EdgeScope::Contour, [0.9645, 0.9593, 132.4, 6.20, 0.9170, 17.49]),
    (0.005, EdgeScope::Axis,    [0.9761, 0.9714, 134.0, 8.85, 1.0271, 17.93]),
    (0.01,  EdgeScope::Contour, [0.9395, 0.9383, 129.5, 4.95, 0.8119, 16.73]),
    (0.01,  EdgeScope::Axis,    [0.9543, 0.9506, 131.2, 6.30, 0.8664, 17.17]),
    (0.02,  EdgeScope::Contour, [0.9033, 0.9146, 126.2, 3.95, 0.7179, 15.89]),
    (0.02,  EdgeScope::Axis,    [0.9161, 0.9225, 127.3, 4.50, 0.7358, 16.17]),
];

/// The same table's τ_fit columns (from a/a_s = 0.89 and 1.05), seconds.
#[rustfmt::skip]
const SENSITIVITY_TAU_FIT: [[f64; 2]; 6] = [
    [12.30, 11.11],
    [14.79, 14.65],
    [9.94, 8.62],
    [12.21, 11.98],
    [7.92, 6.69],
    [9.24, 8.93],
];

#[test]
fn sensitivity_table_of_validation_md_section_4() {
    let tau = PDMA_TAU_AT_200MN_S;
    for (band, scope, row) in SENSITIVITY {
        let m = model(band, scope);
        let what = |c: &str| format!("band {band}, {scope:?}: {c}");
        let z6 = m.steady(6.0).unwrap().zeta;
        let s62 = m.steady(PE0_45).unwrap().abar;
        let (best_pe, best) = friction_peak(&m);
        assert_printed(&what("zeta(Pe0=6)"), z6, row[0], 4);
        assert_printed(&what("a_s/a0(6.2)"), s62, row[1], 4);
        assert_printed(
            &what("a_s(6.2) µm"),
            s62 * PDMA_A0_AT_200MN_M * 1e6,
            row[2],
            1,
        );
        assert_printed(&what("Pe0 of max Ft/F"), best_pe, row[3], 2);
        assert_printed(&what("max Ft/F"), best, row[4], 4);
        assert_printed(&what("tau a_s^2/a0^2"), tau * s62 * s62, row[5], 2);
    }
}

#[test]
fn relaxation_fits_of_the_sensitivity_table() {
    let tau = PDMA_TAU_AT_200MN_S;
    for ((band, scope, _), fits) in SENSITIVITY.iter().zip(SENSITIVITY_TAU_FIT) {
        let m = model(*band, *scope);
        for (ratio, printed) in [0.89, 1.05].into_iter().zip(fits) {
            let tau_fit = transient(&m, PE0_45, ratio, 60.0 / tau)
                .expect("an admissible transient")
                .tau_fit;
            assert_printed(
                &format!("band {band}, {scope:?}: tau_fit from {ratio}"),
                tau_fit * tau,
                printed,
                2,
            );
        }
    }
}

/// docs/validation.md §4, SI Fig. 3 table: a/a_s at 3, 6, 12, 24, 60 s (samples 10, 20,
/// 40, 80, 200 of 0..60 s), max deviation from P34 in % of a_s, fitted τ_s in s.
#[rustfmt::skip]
const FIG3: [(f64, [f64; 5], f64, f64); 2] = [
    (0.89, [0.9496, 0.9752, 0.9936, 0.9995, 1.0000], 1.9, 9.94),
    (1.05, [1.0268, 1.0141, 1.0039, 1.0003, 1.0000], 1.2, 8.62),
];

#[test]
fn si_fig3_transients_of_validation_md_section_4() {
    let tau = PDMA_TAU_AT_200MN_S;
    let m = model(0.01, EdgeScope::Contour);
    for (ratio, at, dev, fit) in FIG3 {
        let TransientFit {
            steady,
            tau_fit,
            max_dev,
            times,
            abar,
        } = transient(&m, PE0_45, ratio, 60.0 / tau).expect("an admissible transient");
        for (&i, printed) in [10usize, 20, 40, 80, 200].iter().zip(at) {
            assert_printed(
                &format!("start {ratio}: a/a_s at {:.0} s", times[i] * tau),
                abar[i] / steady,
                printed,
                4,
            );
        }
        // The doc gives the deviation in % of a_s to one decimal (1.2453 % from 1.05).
        assert_printed(
            &format!("start {ratio}: max deviation %"),
            100.0 * max_dev,
            dev,
            1,
        );
        assert_printed(
            &format!("start {ratio}: fitted tau_s"),
            tau_fit * tau,
            fit,
            2,
        );
        assert_printed(
            &format!("start {ratio}: tau a_s^2"),
            tau * steady * steady,
            16.73,
            2,
        );
    }
}

/// docs/validation.md §4, linearised relaxation: Pe0, a_s/a0, ζ, τ_lin/τ, ā_s²/2, ratio.
#[rustfmt::skip]
const RELAXATION: [[f64; 6]; 5] = [
    [2.0,    0.99606, 0.99046, 0.4719, 0.4961, 0.951],
    [3.0,    0.98798, 0.97978, 0.4266, 0.4880, 0.874],
    [6.0,    0.94180, 0.93945, 0.2496, 0.4435, 0.563],
    [PE0_45, 0.93827, 0.93680, 0.2401, 0.4402, 0.545],
    [10.0,   0.87332, 0.89051, 0.1206, 0.3813, 0.316],
];

#[test]
fn linearised_relaxation_table_of_validation_md_section_4() {
    let m = model(0.01, EdgeScope::Contour);
    for row in RELAXATION {
        let pe = row[0];
        let s = m.steady(pe).unwrap();
        let (_, tau_lin) = linearised_relaxation(&m, pe);
        let p34 = s.abar * s.abar / 2.0;
        let what = |c: &str| format!("Pe0 = {pe}: {c}");
        assert_printed(&what("a_s/a0"), s.abar, row[1], 5);
        assert_printed(&what("zeta"), s.zeta, row[2], 5);
        assert_printed(&what("tau_lin/tau"), tau_lin, row[3], 4);
        assert_printed(&what("a_s^2/2"), p34, row[4], 4);
        assert_printed(&what("ratio"), tau_lin / p34, row[5], 3);
    }
}
