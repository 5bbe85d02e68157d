//! The typed values of a sweep file: tables, strings, booleans, numbers, whole numbers,
//! spelled choices and parameter values (a number, a list or a range), each refused with
//! its file, line and key when it is of the wrong type.

use super::{limits, Item, Parser, Table, MAX_AXIS_VALUES};
use crate::error::InputError;
use crate::model::params::Param;
use crate::model::spelling::{expected, Spelled};
use toml::de::DeValue;
use toml::Spanned;

impl Parser<'_> {
    /// The value of `item` spelled as one of `T`'s keys ([`Spelled`]).
    pub(super) fn spelled<T: Spelled>(&self, item: &Item, key: &str, what: &str) -> Result<T, InputError> {
        self.choice(item, key, what, T::SPELLINGS)
    }

    /// The value of `item` spelled as one of `table`'s keys; `what` names the choice in
    /// the message (`unknown inflow "x"; expected "bemt", "glauert" or "uniform"`).
    pub(super) fn choice<T: Copy>(
        &self,
        item: &Item,
        key: &str,
        what: &str,
        table: &[(&str, T)],
    ) -> Result<T, InputError> {
        let v = self.string(item, key)?;
        match table.iter().find(|(s, _)| *s == v) {
            Some((_, value)) => Ok(*value),
            None => Err(self.err(
                item.span().start,
                key,
                format!("unknown {what} \"{v}\"; expected {}", expected(table)),
            )),
        }
    }

    /// The error of an unknown key `key` (named `full`), listing the `expected` ones.
    pub(super) fn unknown<T>(&self, key: &Spanned<T>, full: &str, expected: &str) -> InputError {
        self.err(key.span().start, full, format!("unknown key; expected one of: {expected}"))
    }

    /// `item` as a table.
    pub(super) fn table<'t, 'i>(&self, item: &'t Item<'i>, key: &str) -> Result<&'t Table<'i>, InputError> {
        match item.get_ref() {
            DeValue::Table(t) => Ok(t),
            other => {
                Err(self.err(item.span().start, key, format!("must be a table, found {}", type_name(other))))
            }
        }
    }

    /// `item` as a string.
    pub(super) fn string<'t>(&self, item: &'t Item, key: &str) -> Result<&'t str, InputError> {
        match item.get_ref() {
            DeValue::String(s) => Ok(s.as_ref()),
            other => {
                Err(self.err(item.span().start, key, format!("must be a string, found {}", type_name(other))))
            }
        }
    }

    /// `item` as a boolean.
    pub(super) fn boolean(&self, item: &Item, key: &str) -> Result<bool, InputError> {
        match item.get_ref() {
            DeValue::Boolean(b) => Ok(*b),
            other => Err(self.err(
                item.span().start,
                key,
                format!("must be true or false, found {}", type_name(other)),
            )),
        }
    }

    /// `item` as a finite number (an integer or a float).
    pub(super) fn number(&self, item: &Item, key: &str) -> Result<f64, InputError> {
        let v = match item.get_ref() {
            // Past i64 a decimal integer is still a number (refused by its bounds).
            DeValue::Integer(i) => {
                let digits = i.as_str().replace('_', "");
                let wide = || (i.radix() == 10).then(|| digits.parse::<f64>().ok()).flatten();
                i64::from_str_radix(&digits, i.radix()).map(|v| v as f64).ok().or_else(wide)
            }
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            other => {
                return Err(self.err(
                    item.span().start,
                    key,
                    format!("must be a number, found {}", type_name(other)),
                ))
            }
        };
        match v {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(item.span().start, key, "must be a finite number")),
        }
    }

    /// `item` as a whole number in `min..=max`.
    pub(super) fn integer(&self, item: &Item, key: &str, min: i64, max: i64) -> Result<i64, InputError> {
        let DeValue::Integer(i) = item.get_ref() else {
            return Err(self.err(
                item.span().start,
                key,
                format!("must be a whole number, found {}", type_name(item.get_ref())),
            ));
        };
        let v = i64::from_str_radix(&i.as_str().replace('_', ""), i.radix())
            .map_err(|_| self.err(item.span().start, key, "integer out of range"))?;
        if v < min || v > max {
            return Err(self.err(
                item.span().start,
                key,
                format!("must be between {min} and {max}, found {v}"),
            ));
        }
        Ok(v)
    }

    /// A numeric parameter: number, list, or `{ from, to, steps[, spacing] }`.
    pub(super) fn values(&self, item: &Item, key: &str, param: Param) -> Result<Vec<f64>, InputError> {
        let checked = |v: f64, at: usize| -> Result<f64, InputError> {
            param.range().check(v).map(|_| v).map_err(|must| {
                self.err(
                    at,
                    key,
                    format!("value {} out of range: {} must be {must}", limits::shown(v), param.key()),
                )
            })
        };
        match item.get_ref() {
            DeValue::Integer(_) | DeValue::Float(_) => {
                Ok(vec![checked(self.number(item, key)?, item.span().start)?])
            }
            DeValue::Array(list) => {
                if list.is_empty() {
                    return Err(self.err(item.span().start, key, "empty list: give at least one value"));
                }
                if list.len() > MAX_AXIS_VALUES {
                    return Err(self.err(
                        item.span().start,
                        key,
                        format!("more than {MAX_AXIS_VALUES} values"),
                    ));
                }
                self.count_axis(list.len(), item.span().start, key)?;
                list.iter().map(|v| checked(self.number(v, key)?, v.span().start)).collect()
            }
            DeValue::Table(t) => self.range_table(item, t, key, &checked),
            other => Err(self.err(
                item.span().start,
                key,
                format!(
                    "must be a number, a list of numbers or {{ from, to, steps }}, found {}",
                    type_name(other)
                ),
            )),
        }
    }
}

/// How a message names the TOML type of `v`.
fn type_name(v: &DeValue) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}
