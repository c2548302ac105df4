//! What the fuel and the entrance total enthalpy add to the grid, for one evaluation: the
//! composition and the total-enthalpy law along x, and from them the flow equations' stations.
//!
//! Neither depends on the Mach number. Per kilogram of air, with f_m the mixed and f_b the
//! burned fuel-air ratio, the energy E = (1 + f_m) H obeys
//!
//!   dE/dx = h_fuel(T_fuel) df_m/dx + LHV df_b/dx - (St 4/D_h)(1 + f_m)(H - h_wall),
//!
//! (fuel vapour brought in at its temperature, heat of reaction at 298.15 K, wall loss by the
//! Reynolds analogy in enthalpy form with the recovery enthalpy taken as H and h_wall the
//! mixture's enthalpy at the wall temperature), which is linear in E:
//! dE/dx = a(x) - b(x) E with b = St 4/D_h. E is integrated once along the nodes (RK4) and
//! interpolated between them by cubic Hermite polynomials on its one-sided slopes (the heat
//! release's slope jumps at an injector).
//!
//! Burning: the mixed fuel burns with the combustion efficiency, capped smoothly at
//! stoichiometric (fuel beyond it finds no oxygen): f_b = eta_c f_st cap(phi_m).

use super::grid::{Grid, GridPoint};
use crate::engine::flow_ode::{Stage, Station};
use crate::engine::params::ScramjetParams;
use crate::engine::Fuel;
use crate::error::Error;
use crate::physics::thermo::{Composition, Gas, Thermo};
use std::rc::Rc;

/// Width of the smooth cap on burned equivalence ratio around phi = 1.
const RICH_CAP_HALF_WIDTH: f64 = 0.1;

/// Fuel mixed and burned at one x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mixture {
    pub composition: Composition,
    /// d f_m/dx and d f_b/dx, 1/m.
    pub dfm: f64,
    pub dfb: f64,
}

/// The linear energy law at one point: dE/dx = a - b E.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Law {
    a: f64,
    b: f64,
}

#[derive(Debug, Clone, Copy)]
struct NodeEnergy {
    e: f64,
    slope_left: f64,
    slope_right: f64,
}

/// The combustor's sources for one fuel setting and entrance state.
#[derive(Debug, Clone)]
pub struct Combustor<'a> {
    pub p: &'a ScramjetParams,
    pub thermo: &'a Thermo,
    pub grid: &'a Grid,
    pub fuel: Fuel,
    pub mdot_air: f64,
    energy: Vec<NodeEnergy>,
    /// What the fuel fixes at the stations' points (shared between evaluations at the same
    /// fuel).
    fuel_field: Rc<FuelField>,
    /// The stations: one at each node, one at each step's midpoint, and one a hair inside
    /// each step either side of a kink of the heat release (elsewhere a step's end stages use
    /// the node's own: the sources are smooth there, and the hair makes no difference).
    stations: Vec<Station>,
    fuel_enthalpy: f64,
    /// Constituent enthalpies at the wall temperature (for the wall loss).
    wall_enthalpies: [f64; 3],
}

/// What the fuel setting alone fixes at the points the stations stand at: the mixture, the
/// energy law's coefficients and the gas. It does not depend on the flight condition, so an
/// engine evaluated again and again at one fuel setting (a time simulation between fuel
/// changes) builds it once ([`crate::engine::PreparedScramjet`] keeps the last one).
#[derive(Debug, Clone, PartialEq)]
pub struct FuelField {
    fuel: Fuel,
    points: Vec<FuelPoint>,
    /// Per step: the indices into `points` (and the stations) of its start, mid and end.
    steps: Vec<[usize; 3]>,
}

#[derive(Debug, Clone, PartialEq)]
struct FuelPoint {
    at: PointRef,
    mix: Mixture,
    law: Law,
    gas: Gas,
}

/// Where a fuel point lies on the grid: a node, or a stage point of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum PointRef {
    Node(usize),
    Step(usize, Stage),
}

impl PointRef {
    fn of(self, grid: &Grid) -> &GridPoint {
        match self {
            PointRef::Node(i) => &grid.at_nodes()[i],
            PointRef::Step(i, Stage::Start) => &grid.steps()[i].start,
            PointRef::Step(i, Stage::Mid) => &grid.steps()[i].mid,
            PointRef::Step(i, Stage::End) => &grid.steps()[i].end,
        }
    }
}

impl FuelField {
    pub fn new(p: &ScramjetParams, thermo: &Thermo, grid: &Grid, fuel: Fuel) -> FuelField {
        let fuel_enthalpy = thermo.fuel_enthalpy(p.fuel_temperature_k);
        let wall_enthalpies = thermo.constituent_enthalpies(p.wall_temperature_k);
        let point = |at: PointRef| {
            let q = at.of(grid);
            let mix = mixture_of(p, fuel, &q.eta);
            FuelPoint {
                at,
                mix,
                law: law_of(p, fuel_enthalpy, &wall_enthalpies, q, &mix),
                gas: thermo.gas(mix.composition),
            }
        };
        let mut points: Vec<FuelPoint> = Vec::with_capacity(2 * grid.nodes().len() + 8);
        points.extend((0..grid.nodes().len()).map(|i| point(PointRef::Node(i))));
        let mut steps = Vec::with_capacity(grid.steps().len());
        for i in 0..grid.steps().len() {
            let mut at = |stage: Stage, node: usize, kink: bool| {
                if kink {
                    points.push(point(PointRef::Step(i, stage)));
                    points.len() - 1
                } else {
                    node
                }
            };
            let start = at(Stage::Start, i, grid.is_kink(i));
            let mid = at(Stage::Mid, 0, true);
            let end = at(Stage::End, i + 1, grid.is_kink(i + 1));
            steps.push([start, mid, end]);
        }
        FuelField {
            fuel,
            points,
            steps,
        }
    }

    pub fn fuel(&self) -> Fuel {
        self.fuel
    }
}

impl<'a> Combustor<'a> {
    /// The field for air entering at total (sensible) enthalpy `h_total_3`, J/kg.
    pub fn new(
        p: &'a ScramjetParams,
        thermo: &'a Thermo,
        grid: &'a Grid,
        fuel: Fuel,
        h_total_3: f64,
        mdot_air: f64,
    ) -> Result<Combustor<'a>, Error> {
        let fuel_field = Rc::new(FuelField::new(p, thermo, grid, fuel));
        Self::with_fuel_field(p, thermo, grid, fuel_field, h_total_3, mdot_air)
    }

    /// As [`Combustor::new`] on a fuel field built before for this fuel.
    pub fn with_fuel_field(
        p: &'a ScramjetParams,
        thermo: &'a Thermo,
        grid: &'a Grid,
        fuel_field: Rc<FuelField>,
        h_total_3: f64,
        mdot_air: f64,
    ) -> Result<Combustor<'a>, Error> {
        let mut field = Combustor {
            p,
            thermo,
            grid,
            fuel: fuel_field.fuel,
            mdot_air,
            energy: Vec::with_capacity(grid.nodes().len()),
            stations: Vec::with_capacity(fuel_field.points.len()),
            fuel_field: fuel_field.clone(),
            fuel_enthalpy: thermo.fuel_enthalpy(p.fuel_temperature_k),
            wall_enthalpies: thermo.constituent_enthalpies(p.wall_temperature_k),
        };
        field.integrate_energy(h_total_3, &fuel_field);
        let nodes = grid.nodes().len();
        for (k, q) in fuel_field.points.iter().enumerate() {
            field.stations.push(field.station_from(q));
            // Nodes are checked to lie in the gas data's range; the points between them are
            // interpolated between checked values.
            if k < nodes {
                let s = &field.stations[k];
                s.gas
                    .check_enthalpy(s.h_total, "combustor total enthalpy")?;
            }
        }
        Ok(field)
    }

    /// Fuel mixed and burned at a point.
    pub fn mixture(&self, eta: &[(f64, f64); 2]) -> Mixture {
        mixture_of(self.p, self.fuel, eta)
    }

    fn law(&self, q: &GridPoint, mix: &Mixture) -> Law {
        law_of(self.p, self.fuel_enthalpy, &self.wall_enthalpies, q, mix)
    }

    fn integrate_energy(&mut self, h_total_3: f64, fuel_field: &FuelField) {
        let nodes = self.grid.nodes();
        let steps = &fuel_field.steps;
        let points = &fuel_field.points;
        let mut e = h_total_3;
        let mut slope_left = 0.0;
        for i in 0..nodes.len() {
            let Some(step) = steps.get(i) else {
                self.energy.push(NodeEnergy {
                    e,
                    slope_left,
                    slope_right: slope_left,
                });
                break;
            };
            let h = nodes[i + 1] - nodes[i];
            let (start, mid, end) = (
                &points[step[0]].law,
                &points[step[1]].law,
                &points[step[2]].law,
            );
            let rate = |l: &Law, e: f64| l.a - l.b * e;
            let k1 = rate(start, e);
            if i == 0 {
                slope_left = k1;
            }
            self.energy.push(NodeEnergy {
                e,
                slope_left,
                slope_right: k1,
            });
            let k2 = rate(mid, e + 0.5 * h * k1);
            let k3 = rate(mid, e + 0.5 * h * k2);
            let k4 = rate(end, e + h * k3);
            e += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            slope_left = rate(end, e);
        }
    }

    /// E (per kilogram of air) at a point, from the Hermite interpolant.
    fn energy_at(&self, q: &GridPoint) -> f64 {
        let (a, b) = (&self.energy[q.cell], &self.energy[q.cell + 1]);
        let w = &q.hermite;
        w[0] * a.e + w[1] * a.slope_right + w[2] * b.e + w[3] * b.slope_left
    }

    /// The station at a point of the fuel field.
    fn station_from(&self, q: &FuelPoint) -> Station {
        self.station_of(q.at.of(self.grid), &q.mix, &q.law, q.gas)
    }

    fn station_with(&self, q: &GridPoint, mix: &Mixture, law: &Law) -> Station {
        self.station_of(q, mix, law, self.thermo.gas(mix.composition))
    }

    /// The station at grid point `q` with the fuel's `mix`, its energy `law` and the `gas`
    /// of that mixture.
    fn station_of(&self, q: &GridPoint, mix: &Mixture, law: &Law, gas: Gas) -> Station {
        let e = self.energy_at(q);
        let per_mixture = 1.0 / (1.0 + mix.composition.fuel_air_ratio);
        let h_total = e * per_mixture;
        let de = law.a - law.b * e;
        Station {
            dln_area: q.dln_area,
            friction: q.friction,
            dln_mass: mix.dfm * per_mixture,
            injectant_velocity_ratio: self.p.fuel_axial_velocity_ratio,
            h_total,
            dh_total: (de - h_total * mix.dfm) * per_mixture,
            gas,
            composition: mix.composition,
            dfm: mix.dfm,
            dfb: mix.dfb,
        }
    }

    /// The station of step `i` at `stage`, marched downstream or upstream.
    pub fn step_station(&self, i: usize, stage: Stage, upstream: bool) -> &Station {
        let s = &self.fuel_field.steps[i];
        let k = match (stage, upstream) {
            (Stage::Mid, _) => s[1],
            (Stage::Start, false) | (Stage::End, true) => s[0],
            (Stage::End, false) | (Stage::Start, true) => s[2],
        };
        &self.stations[k]
    }

    pub fn node_station(&self, i: usize) -> &Station {
        &self.stations[i]
    }

    /// The station at any x of the combustor (off the grid: throats, shocks, partial steps).
    /// Not checked against the gas data's range: the grid's stations were, when the field was
    /// built, and a point between two of them lies within their range of enthalpy (up to the
    /// interpolant's overshoot, far inside the fits' margin). It used to fall back, silently,
    /// on the station of the node at or before x (another area slope and heat release) when
    /// the check failed; on 5e4 evaluations through the regime switches (Mach 4.5 to 6.5) and
    /// the envelope test that fallback never fired, and where it would the station at x
    /// itself is still the better one.
    pub fn station_at(&self, x: f64) -> Station {
        let q = self
            .grid
            .point(self.p, x.clamp(0.0, self.p.combustor_length_m));
        let mix = self.mixture(&q.eta);
        let law = self.law(&q, &mix);
        self.station_with(&q, &mix, &law)
    }

    /// Fuel mixed and burned at any x of the combustor.
    pub fn mixture_at(&self, x: f64) -> Mixture {
        self.mixture(&self.grid.point(self.p, x).eta)
    }

    /// The terms of the energy law at x for an energy E per kilogram of air: (fuel vapour's
    /// enthalpy brought in, heat of reaction released, wall loss), each per metre, whose sum
    /// is dE/dx. For the conservation checks, which integrate them independently.
    pub fn energy_terms(&self, x: f64, e: f64) -> (f64, f64, f64) {
        let q = self.grid.point(self.p, x);
        let mix = self.mixture(&q.eta);
        let c = mix.composition;
        let h_wall = Thermo::mixture_enthalpy(&self.wall_enthalpies, c);
        let h_total = e / (1.0 + c.fuel_air_ratio);
        (
            self.fuel_enthalpy * mix.dfm,
            self.p.fuel_lower_heating_value_j_kg * mix.dfb,
            -q.wall * (1.0 + c.fuel_air_ratio) * (h_total - h_wall),
        )
    }

    /// Duct height (area per metre of span) at x.
    pub fn area(&self, x: f64) -> f64 {
        super::grid::duct_area(self.p, x).0
    }

    /// Air plus mixed fuel, kg/(s m).
    pub fn mdot(&self, station: &Station) -> f64 {
        self.mdot_air * (1.0 + station.composition.fuel_air_ratio)
    }

    pub fn nodes(&self) -> &[f64] {
        self.grid.nodes()
    }

    pub fn length(&self) -> f64 {
        self.p.combustor_length_m
    }

    /// Energy per kilogram of air E = (1 + f_m) H at the combustor exit, and the terms of its
    /// balance that the law adds up (for the conservation tests).
    pub fn exit_energy(&self) -> f64 {
        self.energy.last().map_or(f64::NAN, |n| n.e)
    }

    pub fn fuel_vapour_enthalpy(&self) -> f64 {
        self.fuel_enthalpy
    }
}

/// Fuel mixed and burned at a point with these mixing efficiencies.
fn mixture_of(p: &ScramjetParams, fuel: Fuel, eta: &[(f64, f64); 2]) -> Mixture {
    let (mut phi, mut dphi) = (0.0, 0.0);
    for (k, stage_phi) in [fuel.phi1, fuel.phi2].into_iter().enumerate() {
        phi += stage_phi * eta[k].0;
        dphi += stage_phi * eta[k].1;
    }
    let fst = p.stoichiometric_fuel_air_ratio;
    let eta_c = p.combustion_efficiency;
    let (burned, slope) = rich_cap(phi);
    Mixture {
        composition: Composition {
            fuel_air_ratio: fst * phi,
            burned_fuel_air_ratio: eta_c * fst * burned,
        },
        dfm: fst * dphi,
        dfb: eta_c * fst * slope * dphi,
    }
}

/// The energy law at a point for a mixture.
fn law_of(
    p: &ScramjetParams,
    fuel_enthalpy: f64,
    wall_enthalpies: &[f64; 3],
    q: &GridPoint,
    mix: &Mixture,
) -> Law {
    let c = mix.composition;
    let h_wall = Thermo::mixture_enthalpy(wall_enthalpies, c);
    Law {
        a: fuel_enthalpy * mix.dfm
            + p.fuel_lower_heating_value_j_kg * mix.dfb
            + q.wall * (1.0 + c.fuel_air_ratio) * h_wall,
        b: q.wall,
    }
}

/// Burned equivalence ratio for a mixed one (1 when rich) and its slope: the identity when
/// lean, 1 when rich, a quadratic blend across phi = 1 so that the heat release has no kink.
pub fn rich_cap(phi: f64) -> (f64, f64) {
    let d = RICH_CAP_HALF_WIDTH;
    if phi <= 1.0 - d {
        (phi, 1.0)
    } else if phi >= 1.0 + d {
        (1.0, 0.0)
    } else {
        let z = phi - (1.0 - d);
        ((1.0 - d) + z - z * z / (4.0 * d), 1.0 - z / (2.0 * d))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rich_cap_is_smooth_and_saturates() {
        let (lo, hi) = (1.0 - RICH_CAP_HALF_WIDTH, 1.0 + RICH_CAP_HALF_WIDTH);
        for x in [lo, hi] {
            let (a, sa) = rich_cap(x - 1e-9);
            let (b, sb) = rich_cap(x + 1e-9);
            assert!((a - b).abs() < 1e-8 && (sa - sb).abs() < 1e-7, "{x}");
        }
        assert_eq!(rich_cap(2.0), (1.0, 0.0));
        assert_eq!(rich_cap(0.5), (0.5, 1.0));
    }
}
