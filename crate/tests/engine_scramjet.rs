//! The dual-mode scramjet, second version, as a whole: what each control volume conserves
//! (isolator, shock train, separated core, combustor, shocks, nozzle), the combustor-exit
//! temperature against Cantera, continuity through the mode switches, the map over the
//! envelope (finite everywhere), the trends the coupling rests on, unstart hysteresis and the
//! paper's validation condition; and the isolator alone: its Waltrup-Billig train, and its
//! balances against Heiser & Pratt and the normal shock.

use aeroprop::engine::combustor::FlowPoint;
use aeroprop::engine::dual_mode::{self, Entry, Matched, Piece};
use aeroprop::engine::isolator::{Isolator, TrainScale};
use aeroprop::engine::{
    FlightCondition, Fuel, IsolatorEntrance, Mode, PreparedScramjet, Scramjet, ScramjetParams,
};
use aeroprop::physics::atmosphere::Atmosphere;
use aeroprop::physics::gas;
use aeroprop::physics::thermo::Thermo;
use serde_json::Value;

fn flight(mach: f64, altitude_m: f64, alpha_deg: f64) -> FlightCondition {
    FlightCondition::new(Atmosphere::Us76, mach, altitude_m, alpha_deg.to_radians()).unwrap()
}

fn fuel(phi1: f64, phi2: f64) -> Fuel {
    Fuel { phi1, phi2 }
}

/// Station 2 at Mach 5 / 22 km, alpha 2.44 deg (the phi1 0.33 cruise trim), from the inlet.
fn cruise_entrance(prepared: &PreparedScramjet) -> IsolatorEntrance {
    let f = flight(5.0, 22_000.0, 2.44);
    let p = ScramjetParams::default();
    let cap = aeroprop::engine::inlet::capture(&f, p.isolator_height_m, prepared.thermo()).unwrap();
    IsolatorEntrance {
        mach: cap.inlet.m2,
        p_pa: cap.p2_pa,
        tt_k: cap.total_temperature_k,
    }
}

mod common;
use common::bisection::{bisect, midpoint, Stop};

// ------------------------------------------------------------------ conservation

/// The balances of one evaluation of the isolator and the combustor, from its parts.
struct Balances {
    /// Stream thrust across the isolator's attached core against its wall shear, relative.
    isolator_momentum: f64,
    /// Energy h + V^2/2 = H at the attached core between the march nodes (interpolated).
    isolator_energy: f64,
    /// The combustor: stream thrust in and out against the wall-pressure and shear
    /// integrals (trapezoid on the points; separated core: pressure only), relative.
    combustor_momentum: f64,
    /// Energy at the exit against the law's terms integrated independently, relative to the
    /// heat released.
    combustor_energy: f64,
    /// Mass at every point: rho V A_core against air plus mixed fuel.
    combustor_mass: f64,
    /// Stream thrust either side of every shock in the combustor.
    shock_momentum: f64,
    matched: Matched,
}

fn balances(p: ScramjetParams, entrance: &IsolatorEntrance, f: Fuel) -> Balances {
    let engine = Scramjet::new(p).unwrap();
    let prepared = engine.prepare().unwrap();
    let (isolator, combustor) = prepared.parts(entrance, f).unwrap();
    let matched = dual_mode::solve(&isolator, &combustor).unwrap();
    let p = &engine.params;

    // Isolator: I(x_s) = I(0) - integral of the wall shear up to the train's leading edge.
    let xs = matched.delivered.train_start_m;
    let i0 = isolator.attached_at(0.0).stream_thrust_n_per_m;
    let is = isolator.attached_at(xs).stream_thrust_n_per_m;
    let isolator_momentum = common::relative_error(is, i0 - isolator.friction_force(xs));
    let gas = isolator.gas();
    let isolator_energy = (0..=40)
        .map(|i| {
            let c = isolator.attached_at(p.isolator_length_m * i as f64 / 40.0);
            let h = gas.enthalpy(c.t_k) + 0.5 * c.velocity_m_s * c.velocity_m_s;
            common::relative_error(h, isolator.h_total())
        })
        .fold(0.0, f64::max);

    let points = matched.points(&combustor);
    let combustor_mass = points
        .iter()
        .map(|q| {
            let station = combustor.station_at(q.x);
            let rho = q.p_pa / (station.gas.r * q.t_k);
            common::relative_error(rho * q.velocity_m_s * q.core_area_m2, q.mdot_kg_s)
        })
        .fold(0.0, f64::max);
    let combustor_momentum = momentum_defect(&points, p.skin_friction_coefficient);
    let shock_momentum = matched
        .pieces
        .iter()
        .filter_map(|piece| match piece {
            Piece::Shock(s) => Some(common::relative_error(
                combustor.stream_thrust(&s.after, aeroprop::engine::flow_ode::Side::Subsonic),
                combustor.stream_thrust(&s.before, aeroprop::engine::flow_ode::Side::Supersonic),
            )),
            _ => None,
        })
        .fold(0.0, f64::max);

    // Energy: E(L) = E(0) + integral of the law's terms, by RK4 on 4000 steps laid between
    // the kinks of the heat release (injectors, ends of mixing), Simpson for the heat released.
    let len = p.combustor_length_m;
    let mut breaks = vec![0.0, len];
    for k in 0..2 {
        breaks.push(p.injector_stations_m[k]);
        breaks.push(p.injector_stations_m[k] + p.mixing_lengths_m[k]);
    }
    breaks.retain(|x| (0.0..=len).contains(x));
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let mut e = isolator.h_total();
    let (mut released, mut expected) = (0.0, e);
    let rate = |x: f64, e: f64| {
        let (a, b, c) = combustor.energy_terms(x, e);
        (a + b + c, b)
    };
    for w in breaks.windows(2) {
        let n = (4000.0 * (w[1] - w[0]) / len).ceil().max(1.0) as usize;
        let h = (w[1] - w[0]) / n as f64;
        for i in 0..n {
            // Stages a hair inside the step, as the model's own.
            let x = w[0] + i as f64 * h;
            let (k1, r1) = rate(x + 1e-9 * h, e);
            let (k2, r2) = rate(x + 0.5 * h, e + 0.5 * h * k1);
            let (k3, _) = rate(x + 0.5 * h, e + 0.5 * h * k2);
            let (k4, r4) = rate(x + (1.0 - 1e-9) * h, e + h * k3);
            let step = h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            e += step;
            expected += step;
            released += h / 6.0 * (r1 + 4.0 * r2 + r4);
        }
    }
    let exit = points.last().unwrap();
    let station = combustor.station_at(exit.x);
    let got = (1.0 + station.composition.fuel_air_ratio) * station.h_total;
    let combustor_energy = (got - expected).abs() / released.max(1.0);

    Balances {
        isolator_momentum,
        isolator_energy,
        combustor_momentum,
        combustor_energy,
        combustor_mass,
        shock_momentum,
        matched,
    }
}

/// I(exit) - I(entrance) - (integral of p dA - integral of tau_w P dx) over the points,
/// relative to I(entrance). Shear acts only where the flow is attached on both ends of a
/// segment; two points at one x are a shock (stream thrust conserved, checked apart).
fn momentum_defect(points: &[FlowPoint], cf: f64) -> f64 {
    let mut sources = 0.0;
    for w in points.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.x == b.x {
            continue;
        }
        sources += 0.5 * (a.p_pa + b.p_pa) * (b.area_m2 - a.area_m2);
        let attached = |q: &FlowPoint| q.core_area_m2 >= q.area_m2 * (1.0 - 1e-9);
        if attached(a) && attached(b) {
            let shear = |q: &FlowPoint| cf * q.p_pa / (q.t_k) * q.velocity_m_s * q.velocity_m_s;
            // rho = p / (R T): R of each point's gas.
            let r =
                |q: &FlowPoint| q.p_pa / (q.mdot_kg_s / (q.velocity_m_s * q.core_area_m2)) / q.t_k;
            let tau = |q: &FlowPoint| shear(q) / r(q);
            sources -= 0.5 * (tau(a) + tau(b)) * (b.x - a.x);
        }
    }
    let (first, last) = (&points[0], points.last().unwrap());
    let shocks: f64 = points
        .windows(2)
        .filter(|w| w[0].x == w[1].x)
        .map(|w| w[1].stream_thrust() - w[0].stream_thrust())
        .sum();
    (last.stream_thrust() - first.stream_thrust() - shocks - sources).abs() / first.stream_thrust()
}

fn with_cells(cells: usize) -> ScramjetParams {
    ScramjetParams {
        combustor_cells: cells,
        ..ScramjetParams::default()
    }
}

/// Attached scram (phi1 0.30), separated scram (0.40), separated ram (0.50), the critical ram
/// point (0.56) at the cruise entrance, and the paper's validation condition, whose stage-2
/// fuel puts a normal shock in the combustor between two thermal throats. Algebraic balances (energy at the points, mass, stream thrust across
/// shocks) to 1e-9 and better; the marched and quadrature parts within their error, which
/// falls at second order (the trapezoid of the check) when the cells are quadrupled.
#[test]
fn every_control_volume_conserves_mass_momentum_and_energy() {
    let engine = Scramjet::default();
    let entrance = cruise_entrance(&engine.prepare().unwrap());
    let validation = IsolatorEntrance {
        mach: 2.0,
        p_pa: 59_000.0,
        tt_k: 1480.0,
    };
    let cases = [
        ("attached scram", entrance, fuel(0.30, 0.0)),
        ("separated scram", entrance, fuel(0.40, 0.0)),
        ("separated ram", entrance, fuel(0.50, 0.0)),
        ("critical", entrance, fuel(0.56, 0.0)),
        (
            "stage 2: two throats, a shock",
            validation,
            fuel(0.481, 0.259),
        ),
    ];
    for (name, entrance, f) in cases {
        let coarse = balances(with_cells(40), &entrance, f);
        let fine = balances(with_cells(160), &entrance, f);
        println!(
            "{name} ({:?}): isolator momentum {:.1e}, energy {:.1e}; combustor mass {:.1e}, \
             energy {:.1e}, momentum {:.1e} (160 cells {:.1e}); shocks {:.1e}",
            coarse.matched.entry,
            coarse.isolator_momentum,
            coarse.isolator_energy,
            coarse.combustor_mass,
            coarse.combustor_energy,
            coarse.combustor_momentum,
            fine.combustor_momentum,
            coarse.shock_momentum,
        );
        assert!(coarse.isolator_momentum < 1e-6, "{name}");
        assert!(coarse.isolator_energy < 1e-9, "{name}");
        assert!(coarse.combustor_mass < 1e-9, "{name}");
        assert!(coarse.combustor_energy < 1e-8, "{name}");
        assert!(coarse.shock_momentum < 1e-8, "{name}");
        let shocks = coarse.matched.shocks.len();
        assert_eq!(
            shocks > 0,
            name.starts_with("stage 2"),
            "{name}: {shocks} shocks"
        );
        assert!(coarse.combustor_momentum < 2e-4, "{name}");
        assert!(
            fine.combustor_momentum < coarse.combustor_momentum / 6.0 + 1e-7,
            "{name}: the defect is the check's quadrature, second order"
        );
    }
}

/// At the reattachment the separated core's state is the attached flow's: same pressure,
/// velocity, temperature and area (the match conserves mass, momentum and energy there).
#[test]
fn the_separated_core_reattaches_onto_the_attached_flow_continuously() {
    let prepared = common::default_engine();
    let entrance = cruise_entrance(&prepared);
    for phi1 in [0.40, 0.50, 0.56] {
        let (isolator, combustor) = prepared.parts(&entrance, fuel(phi1, 0.0)).unwrap();
        let m = dual_mode::solve(&isolator, &combustor).unwrap();
        let Entry::Separated { reattachment_m, .. } = m.entry else {
            panic!("phi1 {phi1}: a separated core expected, got {:?}", m.entry);
        };
        let core = match &m.pieces[0] {
            Piece::Separated { core, .. } => *core,
            other => panic!("{other:?}"),
        };
        let Piece::Attached { side, nodes } = &m.pieces[1] else {
            panic!("attached after the core");
        };
        let attached = combustor.point(&nodes[0], *side);
        let separated = combustor
            .core_point(&core, reattachment_m, attached.t_k)
            .unwrap();
        for (what, a, b) in [
            ("p", attached.p_pa, separated.p_pa),
            ("V", attached.velocity_m_s, separated.velocity_m_s),
            ("T", attached.t_k, separated.t_k),
            ("A", attached.area_m2, separated.core_area_m2),
        ] {
            assert!(
                common::relative_error(a, b) < 1e-9,
                "phi1 {phi1}, {what}: {a} vs {b}"
            );
        }
    }
}

/// The shock train's balances against an independent Rankine-Hugoniot solution for the
/// thermally perfect gas: the isolator's normal-shock limit is the normal shock of the state
/// at the train's leading edge.
#[test]
fn the_normal_shock_limit_is_the_thermally_perfect_normal_shock() {
    let prepared = common::default_engine();
    let entrance = cruise_entrance(&prepared);
    let (isolator, _) = prepared.parts(&entrance, fuel(0.5, 0.0)).unwrap();
    let edge = isolator.attached_at(0.4);
    let shocked = isolator.normal_shock(&edge).unwrap();
    // Rankine-Hugoniot in the density ratio e = rho1/rho2: p2 = p1 + rho1 u1^2 (1 - e),
    // h2 = h1 + u1^2 (1 - e^2)/2, and p2 = rho2 R T2 with h(T2) = h2; bisect on e.
    let gas = isolator.gas();
    let rho1 = edge.p_pa / (gas.r * edge.t_k);
    let u1 = edge.velocity_m_s;
    let h1 = gas.enthalpy(edge.t_k);
    let residual = |e: f64| {
        let p2 = edge.p_pa + rho1 * u1 * u1 * (1.0 - e);
        let h2 = h1 + 0.5 * u1 * u1 * (1.0 - e * e);
        let t2 = gas.temperature_from_enthalpy(h2, 1000.0).unwrap();
        p2 - rho1 / e * gas.r * t2
    };
    // The residual keeps the sign it has at the bracket's low end below the root.
    let low_sign = residual(0.1) > 0.0;
    let e = midpoint(bisect(0.1, 0.99, Stop::Steps(200), |e| {
        (residual(e) > 0.0) == low_sign
    }));
    let p2 = edge.p_pa + rho1 * u1 * u1 * (1.0 - e);
    println!(
        "normal shock at M {:.4}: p2/p1 {:.6} (Rankine-Hugoniot {:.6})",
        edge.mach,
        shocked.p_pa / edge.p_pa,
        p2 / edge.p_pa
    );
    assert!(common::relative_error(shocked.p_pa, p2) < 1e-9);
    assert!(common::relative_error(shocked.velocity_m_s, e * u1) < 1e-9);
}

// ------------------------------------------------------------------ the gas

fn thermo_fixture() -> Value {
    serde_json::from_str(include_str!("../../tools/fixtures/thermo.json")).unwrap()
}

/// Combustor-exit total temperature with combustion efficiency 1, no wall loss and the fuel
/// fully mixed by the exit, against Cantera's complete-combustion temperature on the same
/// inputs (air at Tt3, Jet-A vapour at 800 K, constant enthalpy): the requirement is 1 %; the
/// model and Cantera share the data, so they agree to the enthalpy integration's error.
#[test]
fn combustor_exit_total_temperature_agrees_with_cantera() {
    let f = thermo_fixture();
    let params = ScramjetParams {
        combustion_efficiency: 1.0,
        reynolds_analogy_factor: 0.0,
        fuel_temperature_k: 800.0,
        ..ScramjetParams::default()
    };
    let engine = Scramjet::new(params).unwrap();
    let num = |v: &Value| v.as_f64().unwrap();
    let mut compared = 0;
    for row in f["flames"].as_array().unwrap() {
        let (tt3, phi) = (num(&row["tt3_K"]), num(&row["phi"]));
        // Two stages at equal shares: both have mixed completely at the exit.
        let entrance = IsolatorEntrance {
            mach: 2.2,
            p_pa: 1.2e5,
            tt_k: tt3,
        };
        let (flow, _) = engine
            .prepare()
            .unwrap()
            .evaluate_duct(&entrance, fuel(0.5 * phi, 0.5 * phi), false)
            .unwrap();
        let want = num(&row["complete_combustion_T_K"]);
        let got = flow.combustor.tt4_k;
        println!(
            "Tt3 {tt3} K, phi {phi}: Tt4 {got:.3} K, Cantera complete combustion {want:.3} K \
             (equilibrium {:.1} K)",
            num(&row["equilibrium_T_K"])
        );
        assert!(common::relative_error(got, want) < 1e-6, "{got} vs {want}");
        compared += 1;
    }
    assert_eq!(compared, 4);
}

/// gamma falls as the burned gas heats: about 1.30 at the critical point's combustor exit,
/// against the first version's 1.4 everywhere.
#[test]
fn the_burned_gas_has_the_thermally_perfect_gamma() {
    let engine = Scramjet::default();
    let r = engine
        .prepare()
        .unwrap()
        .evaluate(&flight(5.0, 22_000.0, 2.226), fuel(0.56, 0.0), false)
        .unwrap();
    let c = &r.duct.combustor;
    println!(
        "combustor exit: Tt4 {:.1} K, gamma4 {:.4}",
        c.tt4_k, c.gamma4
    );
    assert!((1.27..1.33).contains(&c.gamma4), "{}", c.gamma4);
    let th = Thermo::thermally_perfect(ScramjetParams::default().stoichiometric_fuel_air_ratio);
    assert!((th.air().gamma(300.0) - 1.4).abs() < 1e-3);
}

// ------------------------------------------------------------------ continuity

/// Largest change of the started margin and relative change of the started thrust between
/// neighbouring points of a sweep while started, after refining: an interval whose change
/// exceeds the limit is bisected down to 1e-6 of its parameter, so that a steep but continuous
/// stretch (the knife edge before unstart falls about 10 margin per unit phi1) is told from a
/// jump, which keeps its size however fine the bisection.
fn worst_jump(
    eval: impl Fn(f64) -> Option<(f64, f64)>,
    lo: f64,
    hi: f64,
    step: f64,
    limit: f64,
) -> (f64, f64) {
    let refine = |a: f64, b: f64, pa: (f64, f64), pb: (f64, f64)| -> (f64, f64) {
        let (mut a, mut b, mut pa, mut pb) = (a, b, pa, pb);
        while b - a > 1e-6 {
            let mid = 0.5 * (a + b);
            let Some(pm) = eval(mid) else { break };
            let left = ((pm.0 - pa.0).abs(), (pm.1 - pa.1).abs() / pm.1);
            let right = ((pb.0 - pm.0).abs(), (pb.1 - pm.1).abs() / pm.1);
            if left.0.max(left.1) >= right.0.max(right.1) {
                (b, pb) = (mid, pm);
            } else {
                (a, pa) = (mid, pm);
            }
        }
        ((pb.0 - pa.0).abs(), (pb.1 - pa.1).abs() / pb.1)
    };
    let n = ((hi - lo) / step).round() as usize;
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut previous: Option<(f64, (f64, f64))> = None;
    for i in 0..=n {
        let v = lo + step * i as f64;
        let Some(here) = eval(v) else {
            previous = None;
            continue;
        };
        if let Some((pv, prev)) = previous {
            let mut jump = ((here.0 - prev.0).abs(), (here.1 - prev.1).abs() / here.1);
            if jump.0 > limit || jump.1 > limit {
                jump = refine(pv, v, prev, here);
            }
            worst = (worst.0.max(jump.0), worst.1.max(jump.1));
        }
        previous = Some((v, here));
    }
    worst
}

/// Through the attached-to-separated switch, the scram-ram switch and on to the knife edge
/// before unstart: in steps of 0.001 in phi1 (at the two Mach 5 trims' alpha) and 0.05 deg in
/// alpha (at phi1 across the switch), no jump in margin larger than 0.01 and none in thrust
/// larger than 1 % while started.
#[test]
fn margin_and_thrust_are_continuous_through_the_mode_switches() {
    let prepared = common::default_engine();
    let at = |alpha: f64, phi1: f64| -> Option<(f64, f64)> {
        let r = prepared
            .evaluate(&flight(5.0, 22_000.0, alpha), fuel(phi1, 0.0), false)
            .unwrap();
        (r.propulsion.mode != Mode::Unstarted)
            .then(|| (r.started.margin.unwrap(), r.started.thrust_n_per_m))
    };
    for alpha in [2.226, 2.44] {
        let (m, t) = worst_jump(|phi| at(alpha, phi), 0.25, 0.62, 0.001, 0.01);
        println!("alpha {alpha}: phi1 sweep, worst margin jump {m:.2e}, thrust {t:.2e}");
        assert!(m <= 0.01 && t <= 0.01, "alpha {alpha}: {m} {t}");
    }
    for phi1 in [0.34, 0.42, 0.45, 0.55] {
        let (m, t) = worst_jump(|alpha| at(alpha, phi1), -2.0, 8.0, 0.05, 0.01);
        println!("phi1 {phi1}: alpha sweep, worst margin jump {m:.2e}, thrust {t:.2e}");
        assert!(m <= 0.01 && t <= 0.01, "phi1 {phi1}: {m} {t}");
    }
}

/// The modes the sweep passes through at the cruise condition, in order: attached scram,
/// separated scram, separated ram, unstart. Between the first two a weak normal shock can
/// stand just upstream of the throat (ram by definition: subsonic flow after a shock in the
/// combustor), in a band of at most about 0.002 in phi1 where the attached flow chokes but no
/// separated core yet has a back pressure above the attached flow's. A characterisation of
/// this model.
#[test]
fn the_cruise_condition_passes_the_modes_in_order() {
    let prepared = common::default_engine();
    let f = flight(5.0, 22_000.0, 2.44);
    let mut sequence: Vec<String> = Vec::new();
    for i in 0..=400 {
        let phi1 = 0.25 + 0.001 * i as f64;
        let r = prepared.evaluate(&f, fuel(phi1, 0.0), false).unwrap();
        let label = match (
            r.propulsion.mode,
            r.duct.stations.reattachment_m,
            r.duct.stations.combustor_shocks_m.len(),
        ) {
            (Mode::Unstarted, _, _) => "unstarted",
            (Mode::Scram, None, _) => "attached scram",
            (Mode::Ram, None, 1) => "combustor shock",
            (Mode::Scram, Some(_), _) => "separated scram",
            (Mode::Ram, Some(_), _) => "separated ram",
            _ => "other",
        };
        if sequence.last().map(|s| s.as_str()) != Some(label) {
            println!("phi1 {phi1:.3}: {label}");
            sequence.push(label.into());
        }
    }
    // The band of the weak shock is narrower than the sweep's step at some conditions.
    sequence.retain(|s| s != "combustor shock");
    assert_eq!(
        sequence,
        [
            "attached scram",
            "separated scram",
            "separated ram",
            "unstarted"
        ]
    );
}

// ------------------------------------------------------------------ the map

#[test]
fn every_point_of_the_envelope_is_finite() {
    let prepared = common::default_engine();
    let (mut ok, mut errors) = (0, Vec::new());
    for mach in [4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0] {
        for alt in [20_000.0, 26_000.0, 32_000.0] {
            for alpha in [-2.0, 0.0, 2.0, 4.0, 6.0, 8.0] {
                for phi1 in [0.0, 0.25, 0.5, 0.75, 1.0] {
                    for phi2 in [0.0, 0.25, 0.5] {
                        for was_unstarted in [false, true] {
                            let f = flight(mach, alt, alpha);
                            match prepared.evaluate_with_profile(
                                &f,
                                fuel(phi1, phi2),
                                was_unstarted,
                            ) {
                                Ok((r, prof)) => {
                                    let pr = &r.propulsion;
                                    let margin = pr.margin.unwrap();
                                    assert!(pr.thrust_n_per_m.is_finite());
                                    assert!(r.started.thrust_n_per_m.is_finite());
                                    assert!(pr.mdot_air_kg_s_per_m.unwrap() > 0.0);
                                    assert!((0.0..=1.0).contains(&margin));
                                    assert_eq!(
                                        margin == 0.0,
                                        pr.mode == Mode::Unstarted
                                            || r.duct.shock_train.margin == 0.0
                                    );
                                    assert!(r.duct.combustor.tt4_k.is_finite());
                                    for v in [
                                        &prof.x_m,
                                        &prof.p_pa,
                                        &prof.mach,
                                        &prof.t_k,
                                        &prof.tt_k,
                                        &prof.core_area_fraction,
                                    ] {
                                        assert!(v.iter().all(|x| x.is_finite() && *x >= 0.0));
                                    }
                                    ok += 1;
                                }
                                Err(e) => errors
                                    .push(format!("M{mach} h{alt} a{alpha} {phi1}/{phi2}: {e}")),
                            }
                        }
                    }
                }
            }
        }
    }
    println!("{ok} evaluations finite, {} errors", errors.len());
    for e in errors.iter().take(10) {
        println!("  {e}");
    }
    assert!(errors.is_empty());
}

/// A regression case: the first engine model failed to converge ("the flow re-chokes") at
/// Mach 6.8-7, phi1 1.2, phi2 0.05-0.35 (30 km, alpha 2 deg), while phi1 1.1 and 1.4 worked.
/// The second model answers on a finer grid around it, started or not.
#[test]
fn the_first_models_convergence_hole_at_mach_7_is_closed() {
    let prepared = Scramjet::default();
    let prepared = prepared.prepare().unwrap();
    let mut evaluated = 0;
    for mach in [6.8, 6.85, 6.9, 6.95, 7.0] {
        for phi1 in [1.1, 1.15, 1.2, 1.25, 1.3, 1.4] {
            for phi2 in [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35] {
                let r = prepared
                    .evaluate(&flight(mach, 30_000.0, 2.0), fuel(phi1, phi2), false)
                    .unwrap_or_else(|e| panic!("Mach {mach}, phi {phi1}/{phi2}: {e}"));
                assert!(r.propulsion.thrust_n_per_m.is_finite());
                assert!(r.started.thrust_n_per_m.is_finite());
                evaluated += 1;
            }
        }
    }
    assert_eq!(evaluated, 210);
}

#[test]
fn margin_falls_and_thrust_rises_with_phi1_while_started() {
    let engine = Scramjet::default();
    for (mach, alt, alpha) in [(5.0, 22_000.0, 2.44), (6.0, 24_000.0, 2.32)] {
        let f = flight(mach, alt, alpha);
        let mut last: Option<(f64, f64)> = None;
        let mut started = 0;
        for i in 0..=50 {
            let phi1 = 0.02 * i as f64;
            let r = engine
                .prepare()
                .unwrap()
                .evaluate(&f, fuel(phi1, 0.0), false)
                .unwrap();
            if r.propulsion.mode == Mode::Unstarted {
                break;
            }
            started += 1;
            let (margin, thrust) = (r.propulsion.margin.unwrap(), r.propulsion.thrust_n_per_m);
            if let Some((m0, t0)) = last {
                assert!(
                    margin <= m0,
                    "M{mach} phi1 {phi1}: margin {margin} after {m0}"
                );
                assert!(
                    thrust > t0,
                    "M{mach} phi1 {phi1}: thrust {thrust} after {t0}"
                );
            }
            last = Some((margin, thrust));
        }
        assert!(started > 10, "M{mach}: started over a useful range");
    }
}

#[test]
fn air_mass_flow_rises_with_alpha() {
    // Over the table mdot ~ sigma MFP(M2) rises with alpha at Mach 4-6. At Mach 7 sigma falls
    // faster (0.442 -> 0.228) than M2 lowers the area ratio, so Mach 7 is left out.
    let engine = Scramjet::default();
    for mach in [4.0, 5.0, 5.5, 6.0] {
        let mut last = 0.0;
        for i in 0..=20 {
            let alpha = -2.0 + 0.5 * i as f64;
            if mach == 4.0 && alpha > 6.0 {
                break;
            }
            let r = engine
                .prepare()
                .unwrap()
                .evaluate(&flight(mach, 22_000.0, alpha), fuel(0.3, 0.0), false)
                .unwrap();
            // The air the inlet captures (an unstarted engine spills part of it).
            let mdot = r.started.mdot_air_kg_s_per_m.unwrap();
            assert!(mdot > last, "M{mach} alpha {alpha}: {mdot} after {last}");
            last = mdot;
        }
    }
}

/// Unstart and restart: latched just past the unstart point, restarted once the started
/// solution's margin is back above the restart margin (0.3), as the rule says.
#[test]
fn the_unstart_latches_until_the_margin_recovers() {
    let engine = Scramjet::default();
    let f = flight(5.0, 22_000.0, 2.44);
    let at = |phi1: f64, latched: bool| {
        engine
            .prepare()
            .unwrap()
            .evaluate(&f, fuel(phi1, 0.0), latched)
            .unwrap()
    };
    assert_eq!(at(0.57, false).propulsion.mode, Mode::Unstarted);
    let just_below = at(0.55, false);
    assert_ne!(just_below.propulsion.mode, Mode::Unstarted);
    assert!(just_below.duct.shock_train.margin < 0.3);
    assert_eq!(at(0.55, true).propulsion.mode, Mode::Unstarted, "latched");
    let recovered = at(0.45, true);
    assert!(recovered.duct.shock_train.margin >= 0.3);
    assert_ne!(recovered.propulsion.mode, Mode::Unstarted, "restarted");
    let unstarted = at(0.57, false);
    let ratio = unstarted.propulsion.thrust_n_per_m / unstarted.started.thrust_n_per_m;
    assert!(
        (ratio - 0.2).abs() < 1e-12,
        "the lumped unstart keeps 0.2 of the thrust"
    );
}

// ------------------------------------------------------------------ validation condition

/// The paper's validation condition (isolator entrance Mach 2, Tt 1480 K, 0.059 MPa, phi 0.74
/// split 0.65 / 0.35): started, with the shape of its Fig. 3 (numbers printed for
/// docs/engine.md): a shock train in the isolator raising the pressure, the highest pressure
/// in the combustor, a second rise where stage 2 burns (a shock onto the second throat's
/// subsonic flow), the expansion through the thermal throats and the nozzle.
#[test]
fn the_papers_validation_condition_is_started_with_the_shape_of_fig_3() {
    let engine = Scramjet::default();
    let entrance = IsolatorEntrance {
        mach: 2.0,
        p_pa: 59_000.0,
        tt_k: 1480.0,
    };
    let (flow, prof) = engine
        .prepare()
        .unwrap()
        .evaluate_duct(&entrance, fuel(0.74 * 0.65, 0.74 * 0.35), false)
        .unwrap();
    let t = &flow.shock_train;
    println!(
        "validation: mode {:?}, margin {:.3}, p3/p2 {:.2}, train {:.3}-{:.3} m, throats {:?}, \
         shocks {:?}, Tt4 {:.0} K",
        flow.mode,
        flow.margin,
        t.pressure_ratio,
        t.start_m,
        t.end_m,
        flow.stations.thermal_throats_m,
        flow.stations.combustor_shocks_m,
        flow.combustor.tt4_k
    );
    assert_ne!(flow.mode, Mode::Unstarted);
    assert!(t.length_m > 0.0 && t.pressure_ratio > 1.5);
    let x3 = flow.stations.isolator_end_m;
    let x_inj2 = flow.stations.injectors_m[1];
    let p_at = |x: f64| {
        let i = prof.x_m.iter().position(|&v| v >= x).unwrap();
        prof.p_pa[i]
    };
    assert!(
        p_at(x3) > 1.5 * entrance.p_pa,
        "the train raises the pressure in the isolator"
    );
    let peak = prof.p_pa.iter().cloned().fold(0.0, f64::max);
    let peak_x = prof.x_m[prof.p_pa.iter().position(|&p| p == peak).unwrap()];
    assert!(
        peak_x > x3 && peak_x < flow.stations.combustor_end_m,
        "the peak in the combustor"
    );
    let shock = flow
        .stations
        .combustor_shocks_m
        .first()
        .copied()
        .expect("a rise at stage 2");
    assert!(shock > x_inj2, "after the stage-2 injector");
    assert!(
        *prof.p_pa.last().unwrap() < 0.2 * peak,
        "the nozzle expands"
    );
    // The numbers docs/engine.md prints, to their precision.
    let st = &flow.stations;
    let shown = [
        format!("{:.3}", flow.margin),
        format!("{:?} {:.3}", t.margin_limit, t.margin_length),
        format!("{:.3}-{:.3}", t.start_m, t.end_m),
        format!("{:.2}", t.pressure_ratio),
        format!("{:.3}", st.reattachment_m.unwrap()),
        format!(
            "{:.3} {:.3}",
            st.thermal_throats_m[0], st.thermal_throats_m[1]
        ),
        format!("{:.3}", shock),
        format!("{:.3}", peak_x),
    ];
    assert_eq!(
        shown,
        [
            "0.628",
            "Pressure 0.756",
            "0.605-0.800",
            "2.29",
            "1.218",
            "1.227 1.586",
            "1.452",
            "1.452"
        ]
    );
}

/// The free-stream tube of the captured air, A0/A2 at alpha 2 deg (docs/engine.md): 8.0 at
/// Mach 5 and 10.7 at Mach 6 with the thermally perfect gas; with cold air, 7.5 and 9.6
/// (the figures the engine's specification quotes).
#[test]
fn the_capture_area_ratios_are_the_documented_ones() {
    let cold = ScramjetParams {
        gas_model: aeroprop::physics::thermo::GasModel::CaloricallyPerfect,
        ..ScramjetParams::default()
    };
    for (params, want) in [
        (ScramjetParams::default(), ["8.0", "10.7"]),
        (cold, ["7.5", "9.6"]),
    ] {
        let engine = Scramjet::new(params).unwrap();
        for (mach, w) in [5.0, 6.0].into_iter().zip(want) {
            let r = engine
                .prepare()
                .unwrap()
                .evaluate(&flight(mach, 22_000.0, 2.0), fuel(0.3, 0.0), false)
                .unwrap();
            assert_eq!(format!("{:.1}", r.capture_area_ratio), w, "Mach {mach}");
        }
    }
}

#[test]
fn waltrup_billig_length_and_distribution_agree() {
    let scale = TrainScale {
        mach: 2.0,
        height_m: 0.1,
        momentum_thickness_m: 1e-3,
        re_theta: 1e4,
    };
    // sqrt(1e-4) / (3 * 10) * (50 * 2 + 170 * 4) = 0.01/30 * 780 = 0.26 m.
    assert!((scale.length(3.0) - 0.26).abs() < 1e-12);
    assert!((scale.pressure_ratio_at(0.26) - 3.0).abs() < 1e-12);
    assert_eq!(scale.length(0.9), 0.0);
}

/// With a calorically perfect gas and no friction the isolator's balances are the
/// textbook ones: Heiser & Pratt's core Mach for a pressure ratio, and the normal shock.
#[test]
fn the_balances_reduce_to_heiser_and_pratt_and_the_normal_shock() {
    let g = 1.4;
    let p = ScramjetParams {
        skin_friction_coefficient: 0.0,
        ..ScramjetParams::default()
    };
    let thermo = Thermo::calorically_perfect(g, 287.0);
    let m2 = 2.2;
    let h_total = thermo.air().enthalpy(1300.0);
    let iso = Isolator::new(&p, &thermo, m2, 1e5, h_total).unwrap();
    let ns = gas::normal_shock(g, m2).unwrap();
    let shocked = iso.normal_shock(&iso.attached_at(0.3)).unwrap();
    assert!((shocked.mach - ns.mach2).abs() < 1e-9, "{}", shocked.mach);
    assert!((shocked.p_pa / 1e5 - ns.p2_p1).abs() < 1e-9 * ns.p2_p1);
    for ratio in [1.5, 3.0, 4.5] {
        let d = iso.delivered(ratio * 1e5).unwrap();
        let core = d.core.unwrap();
        // Heiser & Pratt: p3/p2 = 1 + g M2^2 - g M2 M3 sqrt(psi2/psi3).
        let m3 = core.mach;
        let hp = 1.0 + g * m2 * m2 - g * m2 * m3 * (gas::psi(g, m2) / gas::psi(g, m3)).sqrt();
        assert!((hp - ratio).abs() < 1e-9, "{ratio}: {hp}");
        // A3c/A3 = (p2/p3)(M2/M3) sqrt(psi2/psi3).
        let fraction = (m2 / m3) * (gas::psi(g, m2) / gas::psi(g, m3)).sqrt() / ratio;
        assert!((core.area_fraction - fraction).abs() < 1e-9, "{ratio}");
        assert!(core.area_fraction < 1.0);
    }
    let at_limit = iso.delivered(ns.p2_p1 * 1e5).unwrap().core.unwrap();
    assert!((at_limit.area_fraction - 1.0).abs() < 1e-9);
}
