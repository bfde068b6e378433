//! The technique's parameters, declared once in `params_table.rs`: from that table come
//! the [`AoParams`] struct, each estimator's preset, the validation (which names the field
//! that is out of range), the [`PARAMETERS`] metadata that the command line, the viewer's
//! panel and the tuner iterate, and the parameters the shaders read as they are
//! ([`GpuParameters`], the last members of the push-constant block).
//!
//! The disk estimator's presets are the original sample's (bias 0.2, power 2), which this
//! project reproduces. GTAO's radius multiplier, falloff range, thin-occluder term and
//! power were fitted to the ray-traced truth: `quality --tune --estimators gtao --size
//! 640x360 --spp 256` by the mean raw error of one frame over the nine training views
//! `quality::tune::VIEWS` had then (four scenes; it has six now, and a frozen one) (a second start
//! at x1.5, 0.8, 0.3, 1.2 ended in the same shallow valley at a slightly higher error:
//! x1.265, 0.589, 0, 1.500). docs/quality.md has the views and the errors.

use super::estimator::Estimator;
use crate::error::{Error, Result};

/// What kind of value a parameter takes, and where it may lie.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A number within `range`; the viewer offers `slider` (None: no slider).
    Number { range: (f32, f32), slider: Option<(f32, f32)> },
    /// A whole number within `range`.
    Count { range: (u32, u32), slider: Option<(u32, u32)> },
    /// On or off.
    Switch,
}

/// One parameter's value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Number(f32),
    Count(u32),
    Switch(bool),
}

impl From<f32> for Value {
    fn from(v: f32) -> Value {
        Value::Number(v)
    }
}

impl From<u32> for Value {
    fn from(v: u32) -> Value {
        Value::Count(v)
    }
}

impl From<bool> for Value {
    fn from(v: bool) -> Value {
        Value::Switch(v)
    }
}

/// A parameter's Rust type, taken back out of a [`Value`].
pub trait FromValue: Sized {
    fn from_value(v: Value) -> Option<Self>;
}

impl FromValue for f32 {
    fn from_value(v: Value) -> Option<f32> {
        match v {
            Value::Number(x) => Some(x),
            _ => None,
        }
    }
}

impl FromValue for u32 {
    fn from_value(v: Value) -> Option<u32> {
        match v {
            Value::Count(x) => Some(x),
            _ => None,
        }
    }
}

impl FromValue for bool {
    fn from_value(v: Value) -> Option<bool> {
        match v {
            Value::Switch(x) => Some(x),
            _ => None,
        }
    }
}

impl Value {
    /// The value as `T`, where it is of `T`'s kind.
    pub fn to<T: FromValue>(self) -> Option<T> {
        T::from_value(self)
    }

    /// As a number (a count or a switch as 0, 1, ...), for a search over it.
    pub fn number(self) -> f32 {
        match self {
            Value::Number(x) => x,
            Value::Count(n) => n as f32,
            Value::Switch(b) => f32::from(u8::from(b)),
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{x}"),
            Value::Count(n) => write!(f, "{n}"),
            Value::Switch(b) => f.write_str(if *b { "on" } else { "off" }),
        }
    }
}

/// How a parameter reaches the shaders as it is (a `gpu` row of the table).
pub trait GpuValue {
    type Gpu;
    fn gpu(self) -> Self::Gpu;
}

impl GpuValue for f32 {
    type Gpu = f32;
    fn gpu(self) -> f32 {
        self
    }
}

impl GpuValue for u32 {
    type Gpu = u32;
    fn gpu(self) -> u32 {
        self
    }
}

impl GpuValue for bool {
    type Gpu = u32;
    fn gpu(self) -> u32 {
        u32::from(self)
    }
}

/// One row of the table.
#[derive(Clone, Copy)]
pub struct Parameter {
    /// The field of [`AoParams`].
    pub field: &'static str,
    /// As the API names it in an error (`AoParams::radius`).
    pub path: &'static str,
    /// The command-line flag, without its dashes.
    pub flag: &'static str,
    /// A switch's flag that turns it off (`no-` and the flag).
    pub negated: &'static str,
    /// Its documentation.
    pub doc: &'static str,
    pub kind: Kind,
    /// The estimators that read it.
    pub estimators: &'static [Estimator],
    /// Where the tuner may move it (None: it stays).
    pub tune: Option<(f32, f32)>,
    /// Reads it from a parameter set.
    pub get: fn(&AoParams) -> Value,
    /// Writes it into a parameter set (a value of another kind is ignored).
    pub set: fn(&mut AoParams, Value),
}

impl std::fmt::Debug for Parameter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Parameter").field("field", &self.field).field("kind", &self.kind).finish_non_exhaustive()
    }
}

impl Parameter {
    /// Whether `estimator` reads it.
    pub fn used_by(&self, estimator: Estimator) -> bool {
        self.estimators.contains(&estimator)
    }

    /// Whether its value belongs to an estimator rather than to the scene or the viewer: it
    /// is read by some estimators only, or fitted per estimator.
    pub fn per_estimator(&self) -> bool {
        self.tune.is_some() || self.estimators.len() < Estimator::ALL.len()
    }

    /// Its first doc sentence, for a label or a help line.
    pub fn about(&self) -> &'static str {
        crate::names::first_sentence(self.doc)
    }

    /// Refuses `value` where it lies outside the parameter's range (or is no number).
    pub fn check(&self, value: Value) -> Result<()> {
        let fail = |allowed: String| {
            Err(Error::InvalidParameter { field: self.path, value: value.to_string(), why: format!("is out of range: allowed {allowed}") })
        };
        match (self.kind, value) {
            (Kind::Number { range: (lo, hi), .. }, Value::Number(x)) if !(x.is_finite() && x >= lo && x <= hi) => {
                fail(format!("{lo} to {hi}"))
            }
            (Kind::Count { range: (lo, hi), .. }, Value::Count(n)) if !(lo..=hi).contains(&n) => fail(format!("{lo} to {hi}")),
            _ => Ok(()),
        }
    }

    /// `x` moved into the range of the number parameter `field` (unchanged where there is
    /// no such parameter).
    pub fn clamped(field: &str, x: f32) -> f32 {
        match Parameter::named(field).map(|p| p.kind) {
            Some(Kind::Number { range: (lo, hi), .. }) => x.clamp(lo, hi),
            _ => x,
        }
    }

    /// The parameter whose field is `field`.
    pub fn named(field: &str) -> Option<&'static Parameter> {
        PARAMETERS.iter().find(|p| p.field == field)
    }
}

/// `Some(x)`, or None for nothing.
macro_rules! optional {
    () => {
        None
    };
    ($e:expr) => {
        Some($e)
    };
}

macro_rules! kind {
    (number { range: ($lo:expr, $hi:expr) $(, slider: ($slo:expr, $shi:expr))? }) => {
        Kind::Number { range: ($lo, $hi), slider: optional!($(($slo, $shi))?) }
    };
    (count { range: ($lo:expr, $hi:expr) $(, slider: ($slo:expr, $shi:expr))? }) => {
        Kind::Count { range: ($lo, $hi), slider: optional!($(($slo, $shi))?) }
    };
    (switch {}) => {
        Kind::Switch
    };
}

macro_rules! gpu_type {
    (f32) => {
        f32
    };
    (u32) => {
        u32
    };
    (bool) => {
        u32
    };
}

macro_rules! ao_parameters {
    ($(
        $(#[doc = $doc:literal])*
        $field:ident : $ty:ident = $kind:ident $kargs:tt,
            flag $flag:literal, preset [$($preset:expr),+], for [$($est:ident),+]
            $(, tune ($tlo:expr, $thi:expr))? $(, gpu $gpu:ident)?;
    )*) => {
        /// The technique's parameters: one field per row of the parameter table, each
        /// estimator's preset by [`AoParams::preset`] (the default is the disk's).
        #[derive(Clone, Debug, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default))]
        pub struct AoParams {
            /// Which estimator computes the AO.
            pub estimator: Estimator,
            $( $(#[doc = $doc])* pub $field: $ty, )*
        }

        impl AoParams {
            /// `estimator` with its preset.
            pub fn preset(estimator: Estimator) -> AoParams {
                let at = Estimator::ALL.iter().position(|&e| e == estimator).unwrap_or_default();
                AoParams { estimator, $( $field: [$($preset),+][at], )* }
            }
        }

        $(
            const _: () = assert!(
                [$(stringify!($preset)),+].len() == Estimator::ALL.len(),
                concat!("the parameter ", stringify!($field), " needs one preset per estimator")
            );
        )*

        /// Every parameter, in the table's order.
        pub const PARAMETERS: &[Parameter] = &[$(
            Parameter {
                field: stringify!($field),
                path: concat!("AoParams::", stringify!($field)),
                flag: $flag,
                negated: concat!("no-", $flag),
                doc: concat!($($doc),*),
                kind: kind!($kind $kargs),
                estimators: &[$(Estimator::$est),+],
                tune: optional!($(($tlo, $thi))?),
                get: |p| Value::from(p.$field),
                set: |p, v| {
                    if let Some(v) = v.to() {
                        p.$field = v;
                    }
                },
            },
        )*];

        /// The parameters the shaders read as they are: the last members of the
        /// push-constant block (build.rs adds them to the GLSL one from the same table).
        #[repr(C)]
        #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
        pub struct GpuParameters {
            $( $( pub $gpu: gpu_type!($ty), )? )*
        }

        impl GpuParameters {
            /// Each member and its byte offset, in order.
            pub const MEMBERS: &[(&str, usize)] = &[$( $( (stringify!($gpu), std::mem::offset_of!(GpuParameters, $gpu)), )? )*];

            /// What `params` gives the shaders.
            pub fn of(params: &AoParams) -> GpuParameters {
                GpuParameters { $( $( $gpu: GpuValue::gpu(params.$field), )? )* }
            }
        }
    };
}

include!("params_table.rs");

impl AoParams {
    /// These parameters for `estimator`: its preset's own (those read by some estimators
    /// only, or fitted per estimator), this set's others (radius, scale, blur, jitter).
    pub fn with_estimator(&self, estimator: Estimator) -> AoParams {
        let mut out = AoParams::preset(estimator);
        for p in PARAMETERS.iter().filter(|p| !p.per_estimator()) {
            (p.set)(&mut out, (p.get)(self));
        }
        out
    }

    /// The radius the estimator uses, in scene units.
    pub fn effective_radius(&self) -> f32 {
        self.radius * self.units_per_metre * self.radius_multiplier
    }

    /// Refuses a parameter out of its range, naming its field.
    pub fn validate(&self) -> Result<()> {
        PARAMETERS.iter().try_for_each(|p| p.check((p.get)(self)))
    }
}

impl Default for AoParams {
    /// The original sample's disk estimator and parameters.
    fn default() -> Self {
        AoParams::preset(Estimator::Disk)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_every_field_is_in_the_table_once() {
        for e in Estimator::ALL {
            assert_eq!(AoParams::preset(e).validate().ok(), Some(()), "{e}");
            for level in super::super::Preset::ALL {
                if let Some(p) = level.params_for(e) {
                    assert_eq!(p.validate().ok(), Some(()), "{e} at {level}");
                    assert_eq!((p.estimator, p.slices, p.history_frames), (e, level.params().slices, level.params().history_frames));
                }
            }
        }
        let mut fields: Vec<&str> = PARAMETERS.iter().map(|p| p.field).collect();
        fields.sort_unstable();
        fields.dedup();
        assert_eq!(fields.len(), PARAMETERS.len());
    }

    #[test]
    fn set_and_get_agree_and_refusals_name_the_field() {
        let mut p = AoParams::default();
        let radius = Parameter::named("radius").map(|r| (r.set, r.get));
        let Some((set, get)) = radius else { panic!("radius is a parameter") };
        set(&mut p, Value::Number(-1.0));
        assert_eq!(get(&p), Value::Number(-1.0));
        let message = p.validate().err().map(|e| e.to_string());
        assert_eq!(message.as_deref(), Some("AoParams::radius = -1 is out of range: allowed 0.01 to 100"));
    }
}
