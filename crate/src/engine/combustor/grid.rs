//! The combustor's geometry and march grid: what the parameters alone fix, built once per
//! engine.
//!
//! x is measured from the combustor entrance (station 3) in this module and its neighbours.
//! The duct diverges linearly from A3 = A2 to A4; two injection stages each mix their fuel
//! along a mixing curve eta = 1 - (1 - xi)^k, xi = (x - x_inj)/L_mix, which mixes fastest at
//! the injector and ends with zero slope. The grid is uniform plus the kinks of the heat
//! release (injectors, ends of mixing), so that no Runge-Kutta step straddles a jump in a
//! source's slope.

use crate::engine::flow_ode::{self, Stage};
use crate::engine::params::ScramjetParams;
use crate::numerics::math;

/// The march stations of a combustor and, at every point where a Runge-Kutta step between
/// neighbouring stations takes its sources, what the geometry fixes there. Step i runs from
/// node i to node i + 1; marched upstream the same step uses its points in reverse (its end
/// point, a hair inside the step from node i + 1, is where an upstream step starts).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    nodes: Vec<f64>,
    /// Per node: an injector station, where the slope of the heat release jumps, or the end of
    /// a stage's mixing, where its curvature does.
    kink: Vec<bool>,
    /// The points of each step.
    steps: Vec<StepPoints>,
    /// The points at the nodes themselves (profiles and node values).
    at_nodes: Vec<GridPoint>,
}

/// The three source points of one Runge-Kutta step (see [`flow_ode::Stage`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepPoints {
    pub start: GridPoint,
    pub mid: GridPoint,
    pub end: GridPoint,
}

/// What the geometry fixes at one x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    pub x: f64,
    pub area: f64,
    pub dln_area: f64,
    /// 4 cf / D_h, 1/m.
    pub friction: f64,
    /// St 4 / D_h: wall heat loss per unit of (H - h_wall), 1/m.
    pub wall: f64,
    /// Mixing efficiency and its x derivative of each stage.
    pub eta: [(f64, f64); 2],
    /// Cell of the enthalpy interpolant the point lies in, and the cubic Hermite weights of
    /// (E_i, h dE_i, E_i+1, h dE_i+1) there.
    pub cell: usize,
    pub hermite: [f64; 4],
}

impl Grid {
    pub fn new(p: &ScramjetParams) -> Grid {
        let nodes = march_stations(p);
        let tiny = 1e-6 * p.combustor_length_m;
        let kink = nodes
            .iter()
            .map(|&x| {
                (0..2).any(|k| {
                    let inj = p.injector_stations_m[k];
                    (x - inj).abs() < tiny || (x - inj - p.mixing_lengths_m[k]).abs() < tiny
                })
            })
            .collect();
        let steps = nodes
            .windows(2)
            .map(|w| {
                let h = w[1] - w[0];
                let at = |stage| GridPoint::new(p, &nodes, flow_ode::stage_x(w[0], h, stage));
                StepPoints {
                    start: at(Stage::Start),
                    mid: at(Stage::Mid),
                    end: at(Stage::End),
                }
            })
            .collect();
        let at_nodes = nodes
            .iter()
            .map(|&x| GridPoint::new(p, &nodes, x))
            .collect();
        Grid {
            nodes,
            kink,
            steps,
            at_nodes,
        }
    }

    pub fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    pub fn steps(&self) -> &[StepPoints] {
        &self.steps
    }

    pub fn at_nodes(&self) -> &[GridPoint] {
        &self.at_nodes
    }

    pub fn is_kink(&self, i: usize) -> bool {
        self.kink[i]
    }

    /// The point at any x (for steps off the grid: throats, shocks, partial steps).
    pub fn point(&self, p: &ScramjetParams, x: f64) -> GridPoint {
        GridPoint::new(p, &self.nodes, x)
    }

    /// Index of the last node at or before x.
    pub fn node_at_or_before(&self, x: f64) -> usize {
        self.nodes.partition_point(|&n| n <= x).saturating_sub(1)
    }
}

impl GridPoint {
    fn new(p: &ScramjetParams, nodes: &[f64], x: f64) -> GridPoint {
        let (area, slope) = duct_area(p, x);
        let (cell, hermite) = hermite_weights(nodes, x);
        GridPoint {
            x,
            area,
            dln_area: slope / area,
            friction: 4.0 * p.skin_friction_coefficient / hydraulic_diameter(area),
            wall: wall_coefficient(p, area),
            eta: mixing(p, x),
            cell,
            hermite,
        }
    }
}

/// Duct height (= area per metre of span) and its slope: linear from A3 = A2.
pub fn duct_area(p: &ScramjetParams, x: f64) -> (f64, f64) {
    let a3 = p.isolator_height_m;
    let slope = a3 * (p.combustor_area_ratio - 1.0) / p.combustor_length_m;
    (a3 + slope * x, slope)
}

/// D_h = 2 A: a two-dimensional channel per metre of span.
fn hydraulic_diameter(area: f64) -> f64 {
    2.0 * area
}

/// St 4 / D_h with the Reynolds analogy St = factor cf / 2.
fn wall_coefficient(p: &ScramjetParams, area: f64) -> f64 {
    let stanton = 0.5 * p.reynolds_analogy_factor * p.skin_friction_coefficient;
    stanton * 4.0 / hydraulic_diameter(area)
}

/// Mixing efficiency of each stage at x, with its x derivative.
fn mixing(p: &ScramjetParams, x: f64) -> [(f64, f64); 2] {
    std::array::from_fn(|k| {
        mixing_efficiency(
            x - p.injector_stations_m[k],
            p.mixing_lengths_m[k],
            p.mixing_exponent,
        )
    })
}

/// eta = 1 - (1 - xi)^k for xi = s/L in [0, 1]; its x derivative.
fn mixing_efficiency(s: f64, length: f64, k: f64) -> (f64, f64) {
    if s <= 0.0 {
        return (0.0, 0.0);
    }
    let xi = s / length;
    if xi >= 1.0 {
        return (1.0, 0.0);
    }
    // powf is costly: the usual integer shapes avoid it.
    let rest = if k == 2.0 {
        1.0 - xi
    } else if k == 3.0 {
        (1.0 - xi) * (1.0 - xi)
    } else {
        math::powf(1.0 - xi, k - 1.0)
    };
    (1.0 - rest * (1.0 - xi), k * rest / length)
}

/// Cell of x among the nodes (the last for x at or beyond the end) and the cubic Hermite
/// weights at x, the slope weights multiplied by the cell length.
fn hermite_weights(nodes: &[f64], x: f64) -> (usize, [f64; 4]) {
    let last = nodes.len() - 2;
    let i = nodes
        .partition_point(|&n| n <= x)
        .saturating_sub(1)
        .min(last);
    let h = nodes[i + 1] - nodes[i];
    let t = (x - nodes[i]) / h;
    let (t2, t3) = (t * t, t * t * t);
    (
        i,
        [
            2.0 * t3 - 3.0 * t2 + 1.0,
            (t3 - 2.0 * t2 + t) * h,
            -2.0 * t3 + 3.0 * t2,
            (t3 - t2) * h,
        ],
    )
}

/// Uniform stations plus the kinks of the mixing curves, sorted, without near-duplicates.
fn march_stations(p: &ScramjetParams) -> Vec<f64> {
    let len = p.combustor_length_m;
    let n = p.combustor_cells;
    let mut xs: Vec<f64> = (0..=n).map(|i| len * i as f64 / n as f64).collect();
    for k in 0..2 {
        let x = p.injector_stations_m[k];
        xs.push(x);
        xs.push(x + p.mixing_lengths_m[k]);
    }
    xs.retain(|x| (0.0..=len).contains(x));
    xs.sort_by(f64::total_cmp);
    let tiny = 1e-6 * len;
    xs.dedup_by(|b, a| *b - *a < tiny);
    if let Some(last) = xs.last_mut() {
        *last = len;
    }
    xs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_holds_the_kinks_of_the_heat_release() {
        let p = ScramjetParams::default();
        let g = Grid::new(&p);
        for k in 0..2 {
            let inj = p.injector_stations_m[k];
            assert!(g.nodes().iter().any(|&x| (x - inj).abs() < 1e-12));
            let end = inj + p.mixing_lengths_m[k];
            if end <= p.combustor_length_m {
                assert!(g.nodes().iter().any(|&x| (x - end).abs() < 1e-12));
            }
        }
        assert_eq!(g.nodes()[0], 0.0);
        assert_eq!(*g.nodes().last().unwrap(), p.combustor_length_m);
        assert!(g.nodes().windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn mixing_ends_with_zero_slope_and_full_efficiency() {
        let (eta, slope) = mixing_efficiency(0.6 - 1e-12, 0.6, 2.0);
        assert!((eta - 1.0).abs() < 1e-10 && slope.abs() < 1e-10);
        let (eta, slope) = mixing_efficiency(1e-12, 0.6, 2.0);
        assert!(eta.abs() < 1e-10 && (slope - 2.0 / 0.6).abs() < 1e-9);
    }
}
