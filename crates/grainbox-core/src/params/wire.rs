//! The saved form of [`SimParams`] (the app's settings, JSON, RON): one field per row of
//! [`SPECS`], named as the row, so a new parameter needs nothing here. Counts and numbers
//! are plain; keys that may be `auto` ([`ParamKind::Auto`], [`ParamKind::Either`]) are
//! optional numbers, `None` for `auto`; choices are their names.
//!
//! Older saves load: fields are applied in table order whatever their order in the file
//! (so an old save's `g_eff` still wins over its `tilt`, as it did), a plain number loads
//! where an optional one is expected (older versions wrote `tilt: 0.05`), unknown fields
//! are skipped and missing ones keep their default.

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{PARAM_KEYS, ParamKey, ParamKind, ParamValue, SPECS, SimParams};

impl Serialize for SimParams {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut out = s.serialize_struct("SimParams", SPECS.len())?;
        for spec in &SPECS {
            out.serialize_field(spec.name, &Field(spec.key, self.value(spec.key)))?;
        }
        out.end()
    }
}

/// One field of the saved form.
struct Field(ParamKey, ParamValue);

impl Serialize for Field {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let optional = matches!(self.0.spec().kind, ParamKind::Auto | ParamKind::Either(_));
        match self.1 {
            ParamValue::Auto => s.serialize_none(),
            ParamValue::Number(v) if optional => s.serialize_some(&v),
            ParamValue::Number(v) => s.serialize_f64(v),
            ParamValue::Count(n) => s.serialize_u64(n as u64),
            ParamValue::Base(b) => b.serialize(s),
            ParamValue::Top(t) => t.serialize(s),
            ParamValue::Switch(on) => {
                let name = self.0.name();
                s.serialize_unit_variant(name, u32::from(!on), if on { "on" } else { "off" })
            }
        }
    }
}

impl<'de> Deserialize<'de> for SimParams {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_struct("SimParams", &PARAM_KEYS, Fields)
    }
}

/// Reads the fields of the saved form.
struct Fields;

impl<'de> Visitor<'de> for Fields {
    type Value = SimParams;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "the parameters, by key")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<SimParams, A::Error> {
        let mut values = [None; SPECS.len()];
        while let Some(Name(name)) = map.next_key()? {
            match ParamKey::from_name(&name) {
                Some(key) => values[key as usize] = Some(map.next_value_seed(Value(key))?),
                None => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        let mut p = SimParams::default();
        for (key, value) in ParamKey::ALL.into_iter().zip(values) {
            if let Some(v) = value {
                // Only an inconsistent file (`tilt` and `g_eff` both `auto` with a fixed
                // g_eff no tilt gives) can fail here: that key keeps its default.
                p.set_value(key, v).ok();
            }
        }
        Ok(p)
    }
}

/// Reads one field's value, of its key's kind.
struct Value(ParamKey);

impl<'de> DeserializeSeed<'de> for Value {
    type Value = ParamValue;

    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<ParamValue, D::Error> {
        match self.0.spec().kind {
            ParamKind::Count => usize::deserialize(d).map(ParamValue::Count),
            ParamKind::Number => f64::deserialize(d).map(ParamValue::Number),
            ParamKind::Auto | ParamKind::Either(_) => d.deserialize_any(Optional),
            ParamKind::Choice(names) => d.deserialize_enum(self.0.name(), names, Choice(self.0)),
        }
    }
}

/// A number, or nothing (`None`, `null`: auto); `Some(x)` or plain.
struct Optional;

impl<'de> Visitor<'de> for Optional {
    type Value = ParamValue;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a number or none")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<ParamValue, E> {
        Ok(ParamValue::Number(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<ParamValue, E> {
        Ok(ParamValue::Number(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<ParamValue, E> {
        Ok(ParamValue::Number(v as f64))
    }

    fn visit_none<E: de::Error>(self) -> Result<ParamValue, E> {
        Ok(ParamValue::Auto)
    }

    fn visit_unit<E: de::Error>(self) -> Result<ParamValue, E> {
        Ok(ParamValue::Auto)
    }

    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<ParamValue, D::Error> {
        f64::deserialize(d).map(ParamValue::Number)
    }
}

/// One of a choice key's names.
struct Choice(ParamKey);

impl<'de> Visitor<'de> for Choice {
    type Value = ParamValue;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a value of {}", self.0.name())
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<ParamValue, E> {
        self.0.parse(name).map_err(E::custom)
    }

    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<ParamValue, A::Error> {
        use de::VariantAccess as _;
        let (Name(name), variant) = data.variant()?;
        variant.unit_variant()?;
        self.visit_str(&name)
    }
}

/// A field's or a variant's name (an identifier in RON: `base: thermal`).
struct Name(String);

impl<'de> Deserialize<'de> for Name {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_identifier(NameVisitor)
    }
}

struct NameVisitor;

impl Visitor<'_> for NameVisitor {
    type Value = Name;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "a name")
    }

    fn visit_str<E: de::Error>(self, name: &str) -> Result<Name, E> {
        Ok(Name(name.to_owned()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{BaseModel, Gravity};

    /// Settings saved by grainbox before gravity was a [`Gravity`] (commit 9a98c1a).
    const OLD_DEFAULT: &str = r#"{"n":1000,"lx":175.0,"ly":600.0,"tilt":0.05,"g_eff":null,
        "freq":45.0,"amp":1.85,"alpha":0.9,"alpha_w":0.7,"alpha_b":1.0,"wall_angle":0.0,
        "base":"thermal","top":"wall","tc":0.00001,"v_el":0.1,"init_t":null,"friction":0.0,
        "friction_dt":0.001}"#;
    const OLD_FIXED: &str = r#"{"n":321,"lx":175.0,"ly":600.0,"tilt":0.07,"g_eff":1234.5,
        "freq":45.0,"amp":1.85,"alpha":0.9,"alpha_w":0.7,"alpha_b":1.0,"wall_angle":0.0,
        "base":"piston","top":"wall","tc":0.00001,"v_el":0.1,"init_t":5000.0,"friction":0.0,
        "friction_dt":0.001}"#;

    #[test]
    fn old_saves_load_with_their_meaning() {
        let p: SimParams = serde_json::from_str(OLD_DEFAULT).expect("loads");
        // The old default step (1 ms) loads as written: turned on, friction would run
        // time-stepped as it did then. Everything else is today's default.
        assert_eq!(
            p,
            SimParams {
                friction_dt: 1e-3,
                ..SimParams::default()
            }
        );
        let p: SimParams = serde_json::from_str(OLD_FIXED).expect("loads");
        assert_eq!(p.gravity, Gravity::Fixed(1234.5), "g_eff won over tilt");
        assert_eq!(
            (p.n, p.base, p.init_t),
            (321, BaseModel::Piston, Some(5000.0))
        );
        // Whatever the order of the fields.
        let p: SimParams = serde_json::from_str(r#"{"g_eff": 700, "tilt": 0.1}"#).expect("loads");
        assert_eq!(p.gravity, Gravity::Fixed(700.0));
        // Missing and unknown fields.
        let p: SimParams = serde_json::from_str(r#"{"n": 5, "warp": [1]}"#).expect("loads");
        assert_eq!(
            p,
            SimParams {
                n: 5,
                ..SimParams::default()
            }
        );
        assert!(serde_json::from_str::<SimParams>(r#"{"n": "many"}"#).is_err());
    }

    #[test]
    fn saves_round_trip_and_keep_the_old_shape() {
        for gravity in [Gravity::Tilt(0.08), Gravity::Fixed(2000.0)] {
            let p = SimParams {
                gravity,
                init_t: Some(100.0),
                base: BaseModel::Elastic,
                ..SimParams::default()
            };
            let text = serde_json::to_string(&p).expect("saves");
            let back: SimParams = serde_json::from_str(&text).expect("loads");
            assert_eq!(back, p, "{text}");
        }
        let text = serde_json::to_string(&SimParams::default()).expect("saves");
        let mut old: serde_json::Value = serde_json::from_str(OLD_DEFAULT).expect("json");
        let new: serde_json::Value = serde_json::from_str(&text).expect("json");
        // Only the default friction step changed (exact friction), and `rest` is new.
        old["friction_dt"] = serde_json::json!(0.0);
        old["rest"] = serde_json::json!("on");
        assert_eq!(new, old, "the defaults save in the old shape");
    }
}
