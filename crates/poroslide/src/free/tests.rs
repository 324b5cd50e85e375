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
    for pe in [3.0, 12.4, 25.0] {
        let s = m.steady(pe).unwrap();
        let mut hint: Option<FreeState> = None;
        for f in [0.3, 0.6, 0.9, 1.0, 1.1, 1.3] {
            let a = f * s.abar;
            let t = std::time::Instant::now();
            let r = m.rate_from(a, pe, hint.as_ref());
            let dt = t.elapsed();
            match r {
                Ok(r) => {
                    eprintln!("rate Pe0={pe} a/as={f}: adot={:.6e} F={:.5} front={:.5} rear={:.5} det={:.2} dense={:.1e} it={} {dt:?}", r.abar_dot, r.friction_ratio, r.front_radius_bar, r.rear_radius_bar, r.detachment_angle.to_degrees(), r.dense_margin, r.iterations);
                    hint = Some(r);
                }
                Err(e) => eprintln!("rate Pe0={pe} a/as={f}: {e} {dt:?}"),
            }
            let t = std::time::Instant::now();
            let r = m.rate(a, pe);
            eprintln!("   cold: {:?} {:?}", r.map(|r| r.abar_dot), t.elapsed());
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

#[test]
#[ignore]
fn probe_pe() {
    let m = model();
    let pe: f64 = std::env::var("PE").ok().and_then(|s| s.parse().ok()).unwrap_or(7.0);
    let s6 = m.steady(std::env::var("FROM").ok().and_then(|s| s.parse().ok()).unwrap_or(6.0)).unwrap();
    let t = std::time::Instant::now();
    let r = m.steady_from(pe, Some(&s6));
    eprintln!("{:?} {:?}", r.as_ref().map(|s| (s.abar, s.detachment_angle.to_degrees(), s.rear_radius_bar, s.dense_margin)), t.elapsed());
}

#[test]
#[ignore]
fn band_probe() {
    let m = model();
    let s = m.steady(6.0).unwrap();
    let p = Params { a: s.abar * s.pe0, b: 0.0, depth: 0.01 / s.abar };
    let mut buf = Vec::new();
    let t = s.line.node_angles();
    for &th in t.iter().chain([t[0] - 0.05, t[0] + 0.01, t[0] + 0.02].iter()) {
        let rho = s.line.radius(th);
        let row: Vec<String> = (0..=8).map(|i| {
            let pp = Params { depth: p.depth * i as f64 / 8.0, ..p };
            format!("{:.5}", kernels::ray_margin(&s.alpha, &s.beta, pp, th, rho, 2, false, &mut buf))
        }).collect();
        eprintln!("θ {:.2} ρ {:.6}: μ(d=kD/8, k=0..8 at end) {}", th.to_degrees(), rho, row.join(" "));
    }
}
