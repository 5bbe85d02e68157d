//! The numbers of a [`DesignResult`](crate::model::schema::DesignResult) in JSON, exactly:
//! a finite `f64` is a JSON number (serde_json writes the shortest text that reads back to
//! the same bits, and reads it back so with `float_roundtrip`), a non-finite one the
//! string `"NaN"`, `"inf"` or `"-inf"` (plain serde_json writes all three as `null`, which
//! reads back as no value). Used as `#[serde(with = "crate::model::exact")]` on every
//! column of the result, whatever its kind ([`Exact`]): shard folders store results
//! (`shard::state`) and a merge must write the same rows as a single run.

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A column's value type, stored exactly.
pub trait Exact: Sized {
    /// Writes the value.
    fn put<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error>;
    /// Reads the value.
    fn take<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error>;
}

/// `serialize_with` of any [`Exact`] field.
pub fn serialize<T: Exact, S: Serializer>(v: &T, s: S) -> Result<S::Ok, S::Error> {
    v.put(s)
}

/// `deserialize_with` of any [`Exact`] field.
pub fn deserialize<'de, T: Exact, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
    T::take(d)
}

/// An `f64` as stored: a number, or the name of a non-finite value.
struct Num(f64);

impl Serialize for Num {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.0 {
            v if v.is_finite() => s.serialize_f64(v),
            v if v.is_nan() => s.serialize_str("NaN"),
            v if v > 0.0 => s.serialize_str("inf"),
            _ => s.serialize_str("-inf"),
        }
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Num, D::Error> {
        d.deserialize_any(NumVisitor)
    }
}

struct NumVisitor;

impl Visitor<'_> for NumVisitor {
    type Value = Num;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a number, \"NaN\", \"inf\" or \"-inf\"")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Num, E> {
        Ok(Num(v))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Num, E> {
        Ok(Num(v as f64))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Num, E> {
        Ok(Num(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Num, E> {
        match v {
            "NaN" => Ok(Num(f64::NAN)),
            "inf" => Ok(Num(f64::INFINITY)),
            "-inf" => Ok(Num(f64::NEG_INFINITY)),
            _ => Err(E::invalid_value(de::Unexpected::Str(v), &self)),
        }
    }
}

impl Exact for f64 {
    fn put<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Num(*self).serialize(s)
    }

    fn take<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Num::deserialize(d).map(|n| n.0)
    }
}

impl Exact for Option<f64> {
    fn put<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.map(Num).serialize(s)
    }

    fn take<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<Num>::deserialize(d).map(|n| n.map(|n| n.0))
    }
}

impl Exact for u32 {
    fn put<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u32(*self)
    }

    fn take<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
        u32::deserialize(d)
    }
}

#[cfg(test)]
mod tests {
    use crate::model::schema::{DesignResult, ForwardOutputs};
    use rand::{Rng, SeedableRng};

    /// Every column's bits (NaN as one NaN: its payload is not kept, and no writer shows it).
    fn bits(r: &DesignResult) -> Vec<Option<u64>> {
        let canonical = |v: f64| if v.is_nan() { f64::NAN.to_bits() } else { v.to_bits() };
        crate::model::schema::COLUMNS.iter().map(|c| (c.get)(r).map(canonical)).collect()
    }

    #[test]
    fn results_round_trip_bit_for_bit_non_finite_values_included() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let specials = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -0.0, 0.0, f64::MIN_POSITIVE, 5e-324];
        for k in 0..2000 {
            // Random bit patterns: every exponent, subnormals and non-finite values.
            let mut x = || {
                if k % 3 == 0 {
                    specials[rng.random_range(0..specials.len())]
                } else {
                    f64::from_bits(rng.random())
                }
            };
            let r = DesignResult {
                ct: x(),
                cp: x(),
                figure_of_merit: if k % 5 == 0 { None } else { Some(x()) },
                power_kw: x(),
                status: k,
                forward: Some(ForwardOutputs { ch: x(), trim_iterations: k, ..Default::default() }),
                ..Default::default()
            };
            let text = serde_json::to_string(&r).unwrap();
            let back: DesignResult = serde_json::from_str(&text).unwrap();
            assert_eq!(bits(&back), bits(&r), "{text}");
            assert_eq!(back.status, r.status);
        }
    }

    #[test]
    fn non_numbers_are_refused() {
        let text = serde_json::to_string(&DesignResult::default()).unwrap().replacen("0.0", "\"zero\"", 1);
        assert!(serde_json::from_str::<DesignResult>(&text).is_err(), "{text}");
    }
}
