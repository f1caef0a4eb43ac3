//! Values: [`ParamValue`] (a parameter's value, typed), [`Setting`] (one key set to one
//! value) and the text edge where text becomes a value; [`SimParams::value`] and
//! [`SimParams::set_value`], which read and write one key.

use super::{BaseModel, Gravity, ParamError, ParamKey, SimParams, TopModel};

pub(super) fn parse_f64(key: &str, value: &str) -> Result<f64, ParamError> {
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| ParamError::new(key, format!("'{value}' is not a number")))?;
    if !v.is_finite() {
        return Err(ParamError::new(
            key,
            format!("'{value}' is not a finite number"),
        ));
    }
    Ok(v)
}

/// A parameter's value, typed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A whole number (`n`).
    Count(usize),
    /// A number in the key's unit.
    Number(f64),
    /// Unset: derived (`init_t` from v0²), or decided by the other key of an
    /// [`ParamKind::Either`](super::ParamKind::Either) pair (`g_eff` while the tilt decides).
    Auto,
    /// A base model.
    Base(BaseModel),
    /// A top model.
    Top(TopModel),
    /// A switch: `on` or `off`.
    Switch(bool),
}

impl ParamValue {
    /// The value as a number, where it is one.
    pub fn number(self) -> Option<f64> {
        match self {
            Self::Count(n) => Some(n as f64),
            Self::Number(v) => Some(v),
            _ => None,
        }
    }
}

impl From<f64> for ParamValue {
    fn from(v: f64) -> Self {
        Self::Number(v)
    }
}

impl From<usize> for ParamValue {
    fn from(n: usize) -> Self {
        Self::Count(n)
    }
}

impl From<BaseModel> for ParamValue {
    fn from(b: BaseModel) -> Self {
        Self::Base(b)
    }
}

impl From<bool> for ParamValue {
    fn from(on: bool) -> Self {
        Self::Switch(on)
    }
}

impl From<TopModel> for ParamValue {
    fn from(t: TopModel) -> Self {
        Self::Top(t)
    }
}

impl std::fmt::Display for ParamValue {
    /// As [`ParamKey::parse`] reads it back.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Count(n) => write!(f, "{n}"),
            Self::Number(v) => write!(f, "{v}"),
            Self::Auto => write!(f, "auto"),
            Self::Base(BaseModel::Thermal) => write!(f, "thermal"),
            Self::Base(BaseModel::Piston) => write!(f, "piston"),
            Self::Base(BaseModel::Elastic) => write!(f, "elastic"),
            Self::Top(TopModel::Wall) => write!(f, "wall"),
            Self::Top(TopModel::Open) => write!(f, "open"),
            Self::Switch(true) => write!(f, "on"),
            Self::Switch(false) => write!(f, "off"),
        }
    }
}

/// One key set to one value, typed: what `--set KEY=VALUE`, a URL pair and the JS hook's
/// `set` become once their text is parsed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setting {
    /// The key.
    pub key: ParamKey,
    /// Its value (of the key's kind).
    pub value: ParamValue,
}

impl Setting {
    /// `key` set to `value`.
    pub fn new(key: ParamKey, value: impl Into<ParamValue>) -> Self {
        Self {
            key,
            value: value.into(),
        }
    }

    /// Parses a key and its value from text (the edge: unknown keys and values that
    /// are not of the key's kind are refused here, with the key named).
    pub fn parse(key: &str, value: &str) -> Result<Self, ParamError> {
        let key = ParamKey::named(key)?;
        Ok(Self {
            key,
            value: key.parse(value)?,
        })
    }
}

impl std::fmt::Display for Setting {
    /// `key=value`, as [`Setting::parse`] reads it back.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}={}", self.key.name(), self.value)
    }
}

impl SimParams {
    /// The value of `key`, as set (`auto` where it is derived or the other key of its
    /// pair decides).
    pub fn value(&self, key: ParamKey) -> ParamValue {
        let opt = |v: Option<f64>| v.map_or(ParamValue::Auto, ParamValue::Number);
        match key {
            ParamKey::N => ParamValue::Count(self.n),
            ParamKey::Lx => ParamValue::Number(self.lx),
            ParamKey::Ly => ParamValue::Number(self.ly),
            ParamKey::Tilt => match self.gravity {
                Gravity::Tilt(theta) => ParamValue::Number(theta),
                Gravity::Fixed(_) => ParamValue::Auto,
            },
            ParamKey::GEff => match self.gravity {
                Gravity::Fixed(g) => ParamValue::Number(g),
                Gravity::Tilt(_) => ParamValue::Auto,
            },
            ParamKey::Freq => ParamValue::Number(self.freq),
            ParamKey::Amp => ParamValue::Number(self.amp),
            ParamKey::Alpha => ParamValue::Number(self.alpha),
            ParamKey::AlphaW => ParamValue::Number(self.alpha_w),
            ParamKey::AlphaB => ParamValue::Number(self.alpha_b),
            ParamKey::WallAngle => ParamValue::Number(self.wall_angle),
            ParamKey::Base => ParamValue::Base(self.base),
            ParamKey::Top => ParamValue::Top(self.top),
            ParamKey::Tc => ParamValue::Number(self.tc),
            ParamKey::VEl => ParamValue::Number(self.v_el),
            ParamKey::InitT => opt(self.init_t),
            ParamKey::Friction => ParamValue::Number(self.friction),
            ParamKey::FrictionDt => ParamValue::Number(self.friction_dt),
            ParamKey::Rest => ParamValue::Switch(self.rest),
        }
    }

    /// The number `key` stands for now, derived ones included: g_eff from the tilt, the
    /// tilt that gives a fixed g_eff (`None` where no tilt does), init_t = v0². `None` for
    /// the choices.
    pub fn resolved(&self, key: ParamKey) -> Option<f64> {
        match (key, self.value(key)) {
            (ParamKey::Tilt, ParamValue::Auto) => Gravity::tilt_for(self.g_eff()),
            (ParamKey::GEff, _) => Some(self.g_eff()),
            (ParamKey::InitT, _) => Some(self.initial_temperature()),
            (_, v) => v.number(),
        }
    }

    /// Sets `key` to `value`; on error (a value of the wrong kind, or `g_eff = auto` for
    /// a g_eff no tilt gives) `self` is unchanged. Nothing else changes: `tilt` and `g_eff`
    /// select how gravity is given ([`Gravity`]). Does not check the whole set: call
    /// [`SimParams::validate`] afterwards.
    pub fn set_value(&mut self, key: ParamKey, value: ParamValue) -> Result<(), ParamError> {
        let wrong = || ParamError::of(key, format!("'{value}' is not a value of it"));
        let number = || match value {
            ParamValue::Number(v) if v.is_finite() => Ok(v),
            _ => Err(wrong()),
        };
        let auto = || match value {
            ParamValue::Auto => Ok(None),
            _ => number().map(Some),
        };
        match key {
            ParamKey::N => match value {
                ParamValue::Count(n) => self.n = n,
                _ => return Err(wrong()),
            },
            ParamKey::Lx => self.lx = number()?,
            ParamKey::Ly => self.ly = number()?,
            ParamKey::Tilt => {
                self.gravity = match auto()? {
                    Some(theta) => Gravity::Tilt(theta),
                    None => self.gravity.as_fixed(),
                }
            }
            ParamKey::GEff => {
                self.gravity = match auto()? {
                    Some(g) => Gravity::Fixed(g),
                    None => self.gravity.as_tilt().ok_or_else(|| {
                        ParamError::of(
                            key,
                            format!(
                                "auto: no tilt gives {} mm/s² (at most {:.0}); set tilt instead",
                                self.g_eff(),
                                Gravity::MOST_TILTED
                            ),
                        )
                    })?,
                }
            }
            ParamKey::Freq => self.freq = number()?,
            ParamKey::Amp => self.amp = number()?,
            ParamKey::Alpha => self.alpha = number()?,
            ParamKey::AlphaW => self.alpha_w = number()?,
            ParamKey::AlphaB => self.alpha_b = number()?,
            ParamKey::WallAngle => self.wall_angle = number()?,
            ParamKey::Base => match value {
                ParamValue::Base(b) => self.base = b,
                _ => return Err(wrong()),
            },
            ParamKey::Top => match value {
                ParamValue::Top(t) => self.top = t,
                _ => return Err(wrong()),
            },
            ParamKey::Tc => self.tc = number()?,
            ParamKey::VEl => self.v_el = number()?,
            ParamKey::InitT => self.init_t = auto()?,
            ParamKey::Friction => self.friction = number()?,
            ParamKey::FrictionDt => self.friction_dt = number()?,
            ParamKey::Rest => match value {
                ParamValue::Switch(on) => self.rest = on,
                _ => return Err(wrong()),
            },
        }
        Ok(())
    }

    /// Applies `s` (see [`SimParams::set_value`]).
    pub fn apply(&mut self, s: Setting) -> Result<(), ParamError> {
        self.set_value(s.key, s.value)
    }

    /// Sets one key from its text value (the text edge, e.g. for scripted tests); on
    /// error `self` is unchanged. Does not check the whole set: call
    /// [`SimParams::validate`] afterwards.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ParamError> {
        self.apply(Setting::parse(key, value)?)
    }

    /// The value of `key` as text (the inverse of [`SimParams::set`]).
    pub fn get(&self, key: &str) -> Option<String> {
        ParamKey::from_name(key).map(|k| self.value(k).to_string())
    }
}
