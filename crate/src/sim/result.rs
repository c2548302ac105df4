//! What a run produces: columns of numbers sampled every `sample_s`, and the events.

use super::protection::Limiter;
use super::scenario::Model;
use crate::engine::isolator::MarginLimit;
use crate::engine::{FlightCondition, Fuel, Mode};
use serde::Serialize;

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

/// A result column of names rather than numbers, with its categories in the order a plot
/// stacks them, lowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CategoryColumn {
    pub name: &'static str,
    pub description: &'static str,
    pub categories: &'static [&'static str],
}

/// One entry of the column table: numbers or names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResultColumn {
    Number(Column),
    Category(CategoryColumn),
}

impl ResultColumn {
    const fn number(
        name: &'static str,
        unit: &'static str,
        symbol: &'static str,
        description: &'static str,
    ) -> ResultColumn {
        ResultColumn::Number(Column::new(name, unit, symbol, description))
    }

    const fn category(
        name: &'static str,
        description: &'static str,
        categories: &'static [&'static str],
    ) -> ResultColumn {
        ResultColumn::Category(CategoryColumn {
            name,
            description,
            categories,
        })
    }

    pub const fn name(&self) -> &'static str {
        match self {
            ResultColumn::Number(c) => c.name,
            ResultColumn::Category(c) => c.name,
        }
    }
}

/// A column's element: a number, or a name as JSON writes it.
pub trait Cell: Sized {
    /// The column as numbers (`None` for a column of names).
    fn numbers(values: &[Self]) -> Option<&[f64]>;
    /// The element as CSV writes it: a number in Rust's shortest round-trip form, a name as
    /// JSON writes it; `None` for a quantity not computed (NaN, `null`).
    fn text(&self) -> Option<String>;
}

impl Cell for f64 {
    fn numbers(values: &[f64]) -> Option<&[f64]> {
        Some(values)
    }
    fn text(&self) -> Option<String> {
        self.is_finite().then(|| format!("{self}"))
    }
}

macro_rules! named_cell {
    ($($t:ty),*) => {$(
        impl Cell for $t {
            fn numbers(_: &[Self]) -> Option<&[f64]> {
                None
            }
            fn text(&self) -> Option<String> {
                crate::names::try_name(self)
            }
        }
    )*};
}
named_cell!(Mode, Limiter, Option<MarginLimit>);

/// The result columns, declared once: each field of [`Columns`] with its key in JSON and CSV
/// and its description ([`COLUMNS`], [`CATEGORY_COLUMNS`]), in output order.
macro_rules! result_columns {
    ($(
        $(#[$doc:meta])*
        $field:ident: $ty:ty = $key:literal => $kind:ident($($arg:expr),* $(,)?);
    )*) => {
        /// One `Vec` per signal, the names an interface other tools rely on (extend, never
        /// rename). Quantities a model does not compute (the margin of the Parker fit) are NaN
        /// here, `null` in JSON and empty in CSV.
        #[derive(Debug, Clone, PartialEq, Default, Serialize)]
        pub struct Columns {
            $(
                $(#[$doc])*
                #[serde(rename = $key)]
                pub $field: Vec<$ty>,
            )*
        }

        /// Every result column in output order (JSON keys, CSV columns).
        pub const RESULT_COLUMNS: [ResultColumn; [$($key),*].len()] =
            [$(ResultColumn::$kind($key, $($arg),*)),*];

        impl Columns {
            /// Each column's key and its numbers (`None` for a column of names), in
            /// [`RESULT_COLUMNS`] order.
            fn all_numbers(&self) -> Vec<(&'static str, Option<&[f64]>)> {
                vec![$(($key, <$ty as Cell>::numbers(&self.$field))),*]
            }

            /// Each column's key and the text of sample `i`, in [`RESULT_COLUMNS`] order.
            pub fn texts(&self, i: usize) -> [(&'static str, Option<String>); RESULT_COLUMNS.len()] {
                [$(($key, self.$field[i].text())),*]
            }

            /// The columns of names by key, with their elements' texts, in
            /// [`CATEGORY_COLUMNS`] order.
            pub fn categories(&self) -> Vec<(&'static str, Vec<Option<String>>)> {
                let mut out = Vec::new();
                $(
                    if <$ty as Cell>::numbers(&self.$field).is_none() {
                        out.push(($key, self.$field.iter().map(Cell::text).collect()));
                    }
                )*
                out
            }
        }
    };
}

result_columns! {
    t_s: f64 = "t_s" => number("s", "t", "time");
    mach: f64 = "mach" => number("1", "M", "flight Mach number");
    velocity_m_s: f64 = "velocity_m_s" => number("m/s", "V", "flight speed");
    altitude_m: f64 = "altitude_m" => number("m", "h", "altitude");
    altitude_ref_m: f64 = "altitude_ref_m" => number(
        "m",
        "h_r",
        "the altitude reference the controller tracks: the command through the reference \
         model (command_shaping), equal to it where the command is within its limits",
    );
    alpha_deg: f64 = "alpha_deg" => number("deg", "α", "angle of attack");
    theta_deg: f64 = "theta_deg" => number("deg", "θ", "pitch angle");
    q_deg_s: f64 = "q_deg_s" => number("deg/s", "q", "pitch rate");
    delta_e_deg: f64 = "delta_e_deg" => number("deg", "δe", "elevator deflection");
    phi1: f64 = "phi1" => number(
        "1",
        "φ1 cmd",
        "stage-1 fuel equivalence ratio, commanded (what the engine protection allowed)",
    );
    phi2: f64 = "phi2" => number(
        "1",
        "φ2 cmd",
        "stage-2 fuel equivalence ratio, commanded (what the engine protection allowed)",
    );
    thrust_n_per_m: f64 = "thrust_N_per_m" => number("N/m", "T", "thrust per metre of span");
    thrust_moment_nm_per_m: f64 = "thrust_moment_Nm_per_m" => number(
        "N m/m",
        "M_T",
        "pitching moment of the thrust per metre of span",
    );
    pitch_moment_nm_per_m: f64 = "pitch_moment_Nm_per_m" => number(
        "N m/m",
        "M total",
        "total pitching moment per metre of span",
    );
    drag_n_per_m: f64 = "drag_N_per_m" => number("N/m", "D", "drag per metre of span");
    mdot_air_kg_s_per_m: f64 = "mdot_air_kg_s_per_m" => number(
        "kg/(s m)",
        "ṁ air",
        "air mass flow captured per metre of span (null where the model does not compute it)",
    );
    margin: f64 = "margin" => number(
        "1",
        "margin",
        "the isolator's safety margin, the distance to unstart: the lower of margin_length and \
         margin_pressure, 0 when unstarted (null where the model does not compute it)",
    );
    /// The engine's mode, by how much of the engine works (the Parker fit's `unmodelled` is
    /// none of the categories and is not plotted).
    mode: Mode = "mode" => category(
        "the engine's operating mode",
        &["unstarted", "ram", "scram"],
    );
    // Extensions beyond the first published columns (appended: the order is an interface).
    /// Equivalence ratios burning after the cooling-channel lag.
    phi1_effective: f64 = "phi1_effective" => number(
        "1",
        "φ1 eff",
        "stage-1 equivalence ratio burning, after the fuel lag",
    );
    phi2_effective: f64 = "phi2_effective" => number(
        "1",
        "φ2 eff",
        "stage-2 equivalence ratio burning, after the fuel lag",
    );
    /// Angle of attack the intake sees (the trim alpha when uncoupled).
    intake_alpha_deg: f64 = "intake_alpha_deg" => number(
        "deg",
        "α intake",
        "angle of attack the intake sees (the trim value when uncoupled)",
    );
    /// The pilot's fuel demand (the scenario's); `phi1` and `phi2` are what the engine
    /// protection allowed (equal to the demand without it).
    phi1_demand: f64 = "phi1_demand" => number(
        "1",
        "φ1 demand",
        "stage-1 fuel equivalence ratio the scenario demands, before the engine protection",
    );
    phi2_demand: f64 = "phi2_demand" => number(
        "1",
        "φ2 demand",
        "stage-2 fuel equivalence ratio the scenario demands, before the engine protection",
    );
    /// Combustor-exit total temperature, K (NaN for the Parker fit).
    tt4_k: f64 = "tt4_k" => number(
        "K",
        "Tt4",
        "combustor-exit total temperature of the started solution, as the protection sees \
         it (null where the model does not compute it)",
    );
    /// Which limit of the engine protection holds the fuel below the demand.
    protection: Limiter = "protection" => category(
        "the engine protection's limit holding the fuel below the demand",
        &["none", "margin", "temperature"],
    );
    /// The two parts of the started solution's margin (docs/engine.md, "The safety margin"),
    /// clipped to [0, 1]: `margin` is the lower while started; while unstarted they are the
    /// started solution's, which the restart waits for (NaN for the Parker fit).
    margin_length: f64 = "margin_length" => number(
        "1",
        "margin (length)",
        "the margin's length part, 1 - shock-train length / isolator length, of the started \
         solution (also while unstarted; null where the model does not compute it)",
    );
    margin_pressure: f64 = "margin_pressure" => number(
        "1",
        "margin (pressure)",
        "the margin's pressure part, the unused fraction of the pressure rise the isolator holds \
         up to the normal shock, of the started solution (also while unstarted; null where the \
         model does not compute it)",
    );
    /// Which part is the lower: "length" or "pressure" (null for the Parker fit).
    margin_limit: Option<MarginLimit> = "margin_limit" => category(
        "which part of the margin is the lower: the shock train's length or the \
         isolator's pressure rise",
        &["length", "pressure"],
    );
    /// The altitude command as the scenario gives it, before the reference model.
    altitude_cmd_m: f64 = "altitude_cmd_m" => number(
        "m",
        "h_cmd",
        "the altitude command as the scenario gives it, before the reference model",
    );
    /// The LQR gain on altitude the law uses at the sample: the design's, or with
    /// `controller.schedule` the one interpolated at the flight Mach.
    k_h_rad_per_m: f64 = "k_h_rad_per_m" => number(
        "rad/m",
        "K_h",
        "the controller's gain on altitude in use, elevator per metre (interpolated in Mach \
         with a gain schedule)",
    );
}

/// How many of [`RESULT_COLUMNS`] are numbers.
const NUMBER_COUNT: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < RESULT_COLUMNS.len() {
        if let ResultColumn::Number(_) = RESULT_COLUMNS[i] {
            n += 1;
        }
        i += 1;
    }
    n
};

/// The numeric columns in output order: CSV headers, JSON keys, typed-array keys (the names
/// are an interface: extend, never rename). [`RESULT_COLUMNS`]' numbers.
pub const COLUMNS: [Column; NUMBER_COUNT] = {
    let mut out = [Column::new("", "", "", ""); NUMBER_COUNT];
    let (mut i, mut n) = (0, 0);
    while i < RESULT_COLUMNS.len() {
        if let ResultColumn::Number(c) = RESULT_COLUMNS[i] {
            out[n] = c;
            n += 1;
        }
        i += 1;
    }
    out
};

/// The string columns, in output order: the engine's mode, the engine protection's active
/// limit and the margin's lower part. The names are those of [`crate::engine::Mode`],
/// [`crate::sim::protection::Limiter`] and [`MarginLimit`] as JSON writes them (tested).
/// [`RESULT_COLUMNS`]' names.
pub const CATEGORY_COLUMNS: [CategoryColumn; RESULT_COLUMNS.len() - NUMBER_COUNT] = {
    const NONE: CategoryColumn = CategoryColumn {
        name: "",
        description: "",
        categories: &[],
    };
    let mut out = [NONE; RESULT_COLUMNS.len() - NUMBER_COUNT];
    let (mut i, mut n) = (0, 0);
    while i < RESULT_COLUMNS.len() {
        if let ResultColumn::Category(c) = RESULT_COLUMNS[i] {
            out[n] = c;
            n += 1;
        }
        i += 1;
    }
    out
};

impl Columns {
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// The numeric columns by name, in [`COLUMNS`] order.
    pub fn numeric(&self) -> Vec<(&'static str, &[f64])> {
        self.all_numbers()
            .into_iter()
            .filter_map(|(name, values)| Some((name, values?)))
            .collect()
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
