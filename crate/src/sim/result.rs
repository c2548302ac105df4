//! What a run produces: columns of numbers sampled every `sample_s`, and the events.

use super::protection::Limiter;
use super::scenario::Model;
use crate::engine::isolator::MarginLimit;
use crate::engine::{FlightCondition, Fuel, Mode};
use serde::Serialize;

/// One `Vec<f64>` per signal, the names an interface other tools rely on (extend, never
/// rename). Quantities a model does not compute (the margin of the Parker fit) are NaN here,
/// `null` in JSON and empty in CSV.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Columns {
    pub t_s: Vec<f64>,
    pub mach: Vec<f64>,
    pub velocity_m_s: Vec<f64>,
    pub altitude_m: Vec<f64>,
    pub altitude_ref_m: Vec<f64>,
    pub alpha_deg: Vec<f64>,
    pub theta_deg: Vec<f64>,
    pub q_deg_s: Vec<f64>,
    pub delta_e_deg: Vec<f64>,
    pub phi1: Vec<f64>,
    pub phi2: Vec<f64>,
    #[serde(rename = "thrust_N_per_m")]
    pub thrust_n_per_m: Vec<f64>,
    #[serde(rename = "thrust_moment_Nm_per_m")]
    pub thrust_moment_nm_per_m: Vec<f64>,
    #[serde(rename = "pitch_moment_Nm_per_m")]
    pub pitch_moment_nm_per_m: Vec<f64>,
    #[serde(rename = "drag_N_per_m")]
    pub drag_n_per_m: Vec<f64>,
    pub mdot_air_kg_s_per_m: Vec<f64>,
    pub margin: Vec<f64>,
    pub mode: Vec<Mode>,
    // Extensions beyond the first published columns (appended: the order is an interface).
    /// Equivalence ratios burning after the cooling-channel lag.
    pub phi1_effective: Vec<f64>,
    pub phi2_effective: Vec<f64>,
    /// Angle of attack the intake sees (the trim alpha when uncoupled).
    pub intake_alpha_deg: Vec<f64>,
    /// The pilot's fuel demand (the scenario's); `phi1` and `phi2` are what the engine
    /// protection allowed (equal to the demand without it).
    pub phi1_demand: Vec<f64>,
    pub phi2_demand: Vec<f64>,
    /// Combustor-exit total temperature, K (NaN for the Parker fit).
    pub tt4_k: Vec<f64>,
    /// Which limit of the engine protection holds the fuel below the demand.
    pub protection: Vec<Limiter>,
    /// The two parts of the started solution's margin (docs/engine.md, "The safety margin"),
    /// clipped to [0, 1]: `margin` is the lower while started; while unstarted they are the
    /// started solution's, which the restart waits for (NaN for the Parker fit).
    pub margin_length: Vec<f64>,
    pub margin_pressure: Vec<f64>,
    /// Which part is the lower: "length" or "pressure" (null for the Parker fit).
    pub margin_limit: Vec<Option<MarginLimit>>,
}

/// A result column as the page and other programs read it: its key in JSON and CSV, its
/// unit (SI, "1" for a ratio), the symbol a plot's legend gives it, and what it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Column {
    pub name: &'static str,
    pub unit: &'static str,
    pub symbol: &'static str,
    pub description: &'static str,
}

impl Column {
    pub const fn new(
        name: &'static str,
        unit: &'static str,
        symbol: &'static str,
        description: &'static str,
    ) -> Column {
        Column {
            name,
            unit,
            symbol,
            description,
        }
    }
}

const fn column(
    name: &'static str,
    unit: &'static str,
    symbol: &'static str,
    description: &'static str,
) -> Column {
    Column::new(name, unit, symbol, description)
}

/// The numeric columns in output order: CSV headers, JSON keys, typed-array keys (the names
/// are an interface: extend, never rename). `mode` (a string column) follows `margin` in CSV.
pub const COLUMNS: [Column; 25] = [
    column("t_s", "s", "t", "time"),
    column("mach", "1", "M", "flight Mach number"),
    column("velocity_m_s", "m/s", "V", "flight speed"),
    column("altitude_m", "m", "h", "altitude"),
    column("altitude_ref_m", "m", "h_r", "the altitude command"),
    column("alpha_deg", "deg", "α", "angle of attack"),
    column("theta_deg", "deg", "θ", "pitch angle"),
    column("q_deg_s", "deg/s", "q", "pitch rate"),
    column("delta_e_deg", "deg", "δe", "elevator deflection"),
    column(
        "phi1",
        "1",
        "φ1 cmd",
        "stage-1 fuel equivalence ratio, commanded (what the engine protection allowed)",
    ),
    column(
        "phi2",
        "1",
        "φ2 cmd",
        "stage-2 fuel equivalence ratio, commanded (what the engine protection allowed)",
    ),
    column("thrust_N_per_m", "N/m", "T", "thrust per metre of span"),
    column(
        "thrust_moment_Nm_per_m",
        "N m/m",
        "M_T",
        "pitching moment of the thrust per metre of span",
    ),
    column(
        "pitch_moment_Nm_per_m",
        "N m/m",
        "M total",
        "total pitching moment per metre of span",
    ),
    column("drag_N_per_m", "N/m", "D", "drag per metre of span"),
    column(
        "mdot_air_kg_s_per_m",
        "kg/(s m)",
        "ṁ air",
        "air mass flow captured per metre of span (null where the model does not compute it)",
    ),
    column(
        "margin",
        "1",
        "margin",
        "the isolator's safety margin, the distance to unstart: the lower of margin_length and \
         margin_pressure, 0 when unstarted (null where the model does not compute it)",
    ),
    column(
        "phi1_effective",
        "1",
        "φ1 eff",
        "stage-1 equivalence ratio burning, after the fuel lag",
    ),
    column(
        "phi2_effective",
        "1",
        "φ2 eff",
        "stage-2 equivalence ratio burning, after the fuel lag",
    ),
    column(
        "intake_alpha_deg",
        "deg",
        "α intake",
        "angle of attack the intake sees (the trim value when uncoupled)",
    ),
    column(
        "phi1_demand",
        "1",
        "φ1 demand",
        "stage-1 fuel equivalence ratio the scenario demands, before the engine protection",
    ),
    column(
        "phi2_demand",
        "1",
        "φ2 demand",
        "stage-2 fuel equivalence ratio the scenario demands, before the engine protection",
    ),
    column(
        "tt4_k",
        "K",
        "Tt4",
        "combustor-exit total temperature of the started solution, as the protection sees \
         it (null where the model does not compute it)",
    ),
    column(
        "margin_length",
        "1",
        "margin (length)",
        "the margin's length part, 1 - shock-train length / isolator length, of the started \
         solution (also while unstarted; null where the model does not compute it)",
    ),
    column(
        "margin_pressure",
        "1",
        "margin (pressure)",
        "the margin's pressure part, the unused fraction of the pressure rise the isolator holds \
         up to the normal shock, of the started solution (also while unstarted; null where the \
         model does not compute it)",
    ),
];

/// A result column of names rather than numbers, with its categories in the order a plot
/// stacks them, lowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CategoryColumn {
    pub name: &'static str,
    pub description: &'static str,
    pub categories: &'static [&'static str],
}

/// The string columns (after `margin` and at the end in CSV): the engine's mode, by how much
/// of the engine works (the Parker fit's `unmodelled` is none of them and is not plotted), and
/// the engine protection's active limit. The names are those of [`crate::engine::Mode`] and
/// [`crate::sim::protection::Limiter`] as JSON writes them (tested).
pub const CATEGORY_COLUMNS: [CategoryColumn; 3] = [
    CategoryColumn {
        name: "mode",
        description: "the engine's operating mode",
        categories: &["unstarted", "ram", "scram"],
    },
    CategoryColumn {
        name: "protection",
        description: "the engine protection's limit holding the fuel below the demand",
        categories: &["none", "margin", "temperature"],
    },
    CategoryColumn {
        name: "margin_limit",
        description: "which part of the margin is the lower: the shock train's length or the \
                      isolator's pressure rise",
        categories: &["length", "pressure"],
    },
];

/// The names of [`COLUMNS`], in order.
pub const NUMERIC_COLUMNS: [&str; 25] = {
    let mut names = [""; 25];
    let mut i = 0;
    while i < 25 {
        names[i] = COLUMNS[i].name;
        i += 1;
    }
    names
};

impl Columns {
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// The numeric columns by name, in [`NUMERIC_COLUMNS`] order.
    pub fn numeric(&self) -> [(&'static str, &[f64]); 25] {
        let c = self;
        let v: [&[f64]; 25] = [
            &c.t_s,
            &c.mach,
            &c.velocity_m_s,
            &c.altitude_m,
            &c.altitude_ref_m,
            &c.alpha_deg,
            &c.theta_deg,
            &c.q_deg_s,
            &c.delta_e_deg,
            &c.phi1,
            &c.phi2,
            &c.thrust_n_per_m,
            &c.thrust_moment_nm_per_m,
            &c.pitch_moment_nm_per_m,
            &c.drag_n_per_m,
            &c.mdot_air_kg_s_per_m,
            &c.margin,
            &c.phi1_effective,
            &c.phi2_effective,
            &c.intake_alpha_deg,
            &c.phi1_demand,
            &c.phi2_demand,
            &c.tt4_k,
            &c.margin_length,
            &c.margin_pressure,
        ];
        std::array::from_fn(|i| (NUMERIC_COLUMNS[i], v[i]))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    Unstart,
    Restart,
    /// Scram <-> ram transition while started.
    ModeChange,
    ElevatorSaturated,
    ElevatorReleased,
    /// The engine protection took hold of the fuel (detail: which limit).
    ProtectionActive,
    /// The engine protection let the demand through again.
    ProtectionInactive,
    LeftInletTable,
    LeftEnvelope,
    EngineFailed,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Event {
    pub t_s: f64,
    pub kind: EventKind,
    pub detail: String,
}

/// One model's run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Run {
    pub model: Model,
    pub columns: Columns,
    pub events: Vec<Event>,
    /// Why the run ended before `duration_s`, if it did (the columns stop there).
    pub stopped: Option<String>,
    /// What the engine saw at each sample, so its axial profile can be rebuilt on request.
    #[serde(skip)]
    pub engine_inputs: Vec<EngineInput>,
    /// Quasi-steady engine evaluations the run took (the cost of a run is mostly these).
    pub engine_evaluations: usize,
}

/// The engine's inputs at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineInput {
    pub flight: FlightCondition,
    pub fuel: Fuel,
    pub was_unstarted: bool,
}

impl Run {
    /// Time of the first event of a kind.
    pub fn first(&self, kind: EventKind) -> Option<f64> {
        self.events.iter().find(|e| e.kind == kind).map(|e| e.t_s)
    }

    /// Index of the sample nearest to `t`.
    pub fn sample_at(&self, t: f64) -> Option<usize> {
        let times = &self.columns.t_s;
        let i = times.partition_point(|&s| s < t);
        match (i.checked_sub(1), times.get(i)) {
            (Some(j), Some(&after)) if (t - times[j]) < (after - t) => Some(j),
            (_, Some(_)) => Some(i),
            (Some(j), None) => Some(j),
            (None, None) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::Mode;
    use crate::sim::protection::Limiter;

    fn names<T: Serialize>(values: &[T]) -> Vec<String> {
        values
            .iter()
            .map(|v| {
                serde_json::to_value(v)
                    .unwrap()
                    .as_str()
                    .unwrap()
                    .to_string()
            })
            .collect()
    }

    #[test]
    fn the_category_columns_name_the_enums_as_json_writes_them() {
        let [mode, protection, margin_limit] = CATEGORY_COLUMNS;
        let limits = names(&[MarginLimit::Length, MarginLimit::Pressure]);
        assert_eq!(margin_limit.categories, limits);
        let modes = names(&[Mode::Unstarted, Mode::Ram, Mode::Scram]);
        assert_eq!(mode.categories, modes);
        let limits = names(&[Limiter::None, Limiter::Margin, Limiter::Temperature]);
        assert_eq!(protection.categories, limits);
    }
}
