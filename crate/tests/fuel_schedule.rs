//! The fuel demand scheduled in flight Mach (`fuel_schedule`, docs/model.md section 9): its
//! interpolation against hand values, a schedule that is the trim's own fuel leaving the run
//! unchanged, and its refusals naming the field.

use aeroprop::sim::presets;
use aeroprop::sim::scenario::{FuelSchedule, MAX_SCHEDULE_ENTRIES};
use aeroprop::sim::{Model, Run, Scenario, Simulation};

fn table(mach: &[f64], phi1: &[f64], phi2: &[f64]) -> FuelSchedule {
    FuelSchedule {
        mach: mach.to_vec(),
        phi1: phi1.to_vec(),
        phi2: phi2.to_vec(),
    }
}

#[test]
fn the_schedule_interpolates_linearly_and_holds_its_ends() {
    let s = table(&[5.0, 5.5, 6.0], &[0.4, 0.6, 0.5], &[0.0, 0.1, 0.3]);
    // (Mach, phi1, phi2) by hand: below the table the first point, between points the line
    // through them, beyond the table the last point.
    for (mach, phi1, phi2) in [
        (4.0, 0.4, 0.0),
        (5.0, 0.4, 0.0),
        (5.25, 0.5, 0.05),
        (5.5, 0.6, 0.1),
        (5.75, 0.55, 0.2),
        (6.0, 0.5, 0.3),
        (7.0, 0.5, 0.3),
    ] {
        let f = s.at(mach);
        assert!((f.phi1 - phi1).abs() < 1e-12, "{mach}: {}", f.phi1);
        assert!((f.phi2 - phi2).abs() < 1e-12, "{mach}: {}", f.phi2);
    }
    let single = table(&[5.0], &[0.33], &[0.1]);
    assert_eq!((single.at(4.0).phi1, single.at(9.0).phi2), (0.33, 0.1));
}

fn runs(s: &Scenario) -> Vec<Run> {
    let sim = Simulation::new(s).unwrap();
    vec![sim.run(Model::Coupled), sim.run(Model::Uncoupled)]
}

/// The trim's own fuel as a schedule (any Mach): the demand is the same number at every
/// step, so the run is the run without a schedule, bit for bit, fuel steps included.
#[test]
fn a_schedule_at_the_trims_fuel_leaves_the_run_unchanged() {
    let without = presets::preset("fuel-step").unwrap();
    let (phi1, phi2) = (without.initial.phi1, without.initial.phi2);
    let with = Scenario {
        fuel_schedule: Some(table(&[5.0, 7.0], &[phi1, phi1], &[phi2, phi2])),
        ..without.clone()
    };
    for (a, b) in runs(&without).iter().zip(&runs(&with)) {
        assert_eq!(a.columns.len(), b.columns.len());
        for i in 0..a.columns.len() {
            assert_eq!(a.columns.texts(i), b.columns.texts(i), "sample {i}");
        }
        assert_eq!(a.events, b.events);
    }
}

/// The acceleration preset's demand follows its schedule at the flight Mach of each sample
/// until the protection or the steps change it (none here: the unprotected preset).
#[test]
fn the_acceleration_demand_is_its_schedule_at_the_flight_mach() {
    let s = presets::preset("acceleration").unwrap();
    let schedule = s.fuel_schedule.clone().expect("scheduled in Mach");
    for run in runs(&s) {
        let c = &run.columns;
        for i in 0..c.len() {
            let expected = schedule.at(c.mach[i]);
            assert!((c.phi1_demand[i] - expected.phi1).abs() < 1e-12, "{i}");
        }
        let last = c.len() - 1;
        assert!(
            c.phi1_demand[last] > c.phi1_demand[0] + 0.05,
            "the demand rose"
        );
    }
}

fn refused_field(schedule: FuelSchedule) -> String {
    let mut s = presets::preset("acceleration").unwrap();
    s.fuel_schedule = Some(schedule);
    match s.validate() {
        Err(aeroprop::Error::InvalidInput { field, reason }) => {
            println!("{field}: {reason}");
            field
        }
        other => panic!("not refused with a field: {other:?}"),
    }
}

#[test]
fn bad_schedules_are_refused_with_their_field_named() {
    let too_long: Vec<f64> = (0..=MAX_SCHEDULE_ENTRIES)
        .map(|i| 4.0 + 0.01 * i as f64)
        .collect();
    let zeros = vec![0.0; too_long.len()];
    let cases = [
        (table(&[], &[], &[]), "fuel_schedule.mach"),
        (
            table(&[5.0, 5.0], &[0.4, 0.5], &[0.0, 0.0]),
            "fuel_schedule.mach[1]",
        ),
        (
            table(&[5.0, 4.9], &[0.4, 0.5], &[0.0, 0.0]),
            "fuel_schedule.mach[1]",
        ),
        (
            table(&[5.0, 6.0], &[0.4], &[0.0, 0.0]),
            "fuel_schedule.phi1",
        ),
        (
            table(&[5.0, 6.0], &[0.4, 0.5], &[0.0]),
            "fuel_schedule.phi2",
        ),
        (
            table(&[5.0, 6.0], &[0.4, 2.5], &[0.0, 0.0]),
            "fuel_schedule.phi1[1]",
        ),
        (
            table(&[5.0, 6.0], &[0.4, 0.5], &[-0.1, 0.0]),
            "fuel_schedule.phi2[0]",
        ),
        (
            table(&[0.5, 6.0], &[0.4, 0.5], &[0.0, 0.0]),
            "fuel_schedule.mach[0]",
        ),
        (
            table(&[5.0, f64::NAN], &[0.4, 0.5], &[0.0, 0.0]),
            "fuel_schedule.mach[1]",
        ),
        (table(&too_long, &zeros, &zeros), "fuel_schedule.mach"),
    ];
    for (schedule, field) in cases {
        assert_eq!(refused_field(schedule), field);
    }
    // A JSON schedule with a field of its own refused by name.
    let mut v: serde_json::Value =
        serde_json::from_str(&presets::preset("acceleration").unwrap().to_json()).unwrap();
    v["fuel_schedule"]["mach"][1] = serde_json::json!("fast");
    let e = Scenario::from_json(&v.to_string()).unwrap_err();
    assert!(e.to_string().contains("fuel_schedule"), "{e}");
}
