//! Tests of the definition of the free-line model (MODEL.md §10).

use super::*;

fn model() -> FreeModel {
    FreeModel::new(FreeConfig::default()).unwrap()
}

#[test]
#[ignore]
fn explore() {
    let m = model();
    for pe in [1.5, 3.0, 6.0, 10.0, 20.0] {
        let t = std::time::Instant::now();
        let s = m.steady(pe);
        let dt = t.elapsed();
        match s {
            Ok(s) => eprintln!(
                "Pe0={pe}: abar={:.6} F={:.6} front={:.6} rear={:.6} det={:.2} dense={:.2e} it={} ev={} lift+el-pi/2={:.1e} {:?}",
                s.abar, s.friction_ratio, s.front_radius_bar, s.rear_radius_bar,
                s.detachment_angle.to_degrees(), s.dense_margin, s.iterations, s.evaluations,
                s.lift + s.elastic_load - FRAC_PI_2, dt
            ),
            Err(e) => eprintln!("Pe0={pe}: {e} {dt:?}"),
        }
    }
}


#[test]
#[ignore]
fn arc_probe() {
    let m = model();
    for pe in [1.2, 2.0] {
        let prob = Problem::Steady { pe0: pe };
        let g = m.near_circle_guess(1.0, 0.0, pe);
        for dtd in [-20.0f64, -10.0, 0.0, 10.0] {
            let l = ContourLine::new(g.detachment_angle() + dtd.to_radians(), g.arc_values());
            match m.solve_arc(prob, l, Some(1.0), 0.0) {
                Ok(s) => {
                    let e = &s.eval;
                    let mut buf = Vec::new();
                    let prof: Vec<String> = (0..=60).map(|i| {
                        let t = PI * (0.5 + 0.5 * i as f64 / 60.0);
                        format!("{:.0}:{:.4}", t.to_degrees(), kernels::ray_margin(&e.shape.alpha, &e.shape.beta, e.params, t, e.line.radius(t), 20, true, &mut buf))
                    }).collect();
                    eprintln!("profile {}", prof.join(" "));
                    eprintln!("Pe {pe} td {:.2}: area {:.8} dense {:.3e} rear {:.6} it {} vals {:?}", s.eval.line.detachment_angle().to_degrees(), s.eval.abar.powi(2)*s.eval.shape.area, m.dense_of(&s), s.eval.line.radius(PI), s.iterations, s.eval.line.arc_values().iter().map(|v| format!("{v:.5}")).collect::<Vec<_>>());
                }
                Err(e) => eprintln!("Pe {pe} td {:.2}: {e}", (g.detachment_angle() + dtd.to_radians()).to_degrees()),
            }
        }
    }
}
