//! An axis given as `{ from, to, steps[, spacing] }`, and the running size of the grid
//! (refused before an axis beyond [`MAX_DESIGNS`] is allocated).

use super::{Item, Parser, Table, MAX_AXIS_VALUES, MAX_DESIGNS};
use crate::error::InputError;
use crate::sweep::axis::{range_values, Spacing};
use toml::de::DeValue;

impl Parser<'_> {
    /// The values of `{ from, to, steps[, spacing] }` at `item` (table `t`) for `key`,
    /// each checked by `checked` (the key's bounds).
    pub(super) fn range_table(
        &self,
        item: &Item,
        t: &Table,
        key: &str,
        checked: &dyn Fn(f64, usize) -> Result<f64, InputError>,
    ) -> Result<Vec<f64>, InputError> {
        let (mut from, mut to, mut steps, mut spacing) = (None, None, None, Spacing::Linear);
        for (k, v) in t.iter() {
            let name = k.get_ref().as_ref();
            let sub = format!("{key}.{name}");
            match name {
                "from" => from = Some((self.number(v, &sub)?, v.span().start)),
                "to" => to = Some((self.number(v, &sub)?, v.span().start)),
                "steps" => {
                    let n = self.integer(v, &sub, 1, MAX_AXIS_VALUES as i64).map_err(|e| {
                        if matches!(v.get_ref(), DeValue::Integer(_)) {
                            InputError {
                                message: format!("steps must be at least 1 (and at most {MAX_AXIS_VALUES})"),
                                ..e
                            }
                        } else {
                            e
                        }
                    })?;
                    steps = Some((n as usize, v.span().start));
                }
                "spacing" => {
                    spacing = match self.string(v, &sub)? {
                        "linear" => Spacing::Linear,
                        "log" => Spacing::Log,
                        other => {
                            return Err(self.err(
                                v.span().start,
                                &sub,
                                format!("unknown spacing \"{other}\"; expected \"linear\" or \"log\""),
                            ))
                        }
                    }
                }
                _ => return Err(self.unknown(k, &sub, "from, to, steps, spacing")),
            }
        }
        let start = item.span().start;
        let (from, from_at) =
            from.ok_or_else(|| self.err(start, &format!("{key}.from"), "a range needs `from`"))?;
        let (to, to_at) = to.ok_or_else(|| self.err(start, &format!("{key}.to"), "a range needs `to`"))?;
        let (steps, steps_at) =
            steps.ok_or_else(|| self.err(start, &format!("{key}.steps"), "a range needs `steps`"))?;
        checked(from, from_at)?;
        checked(to, to_at)?;
        if steps == 1 && from != to {
            return Err(self.err(
                steps_at,
                &format!("{key}.steps"),
                format!("steps = 1 gives the single value `from`, but to = {to} differs from from = {from}: give steps >= 2, or from = to"),
            ));
        }
        if spacing == Spacing::Log && (from <= 0.0 || to <= 0.0) {
            return Err(self.err(from_at, key, "log spacing needs from > 0 and to > 0"));
        }
        self.count_axis(steps, start, key)?;
        range_values(from, to, steps, spacing).into_iter().map(|v| checked(v, start)).collect()
    }

    /// Counts an axis of `n` values into the grid's size; refuses it (at `at`, `key`)
    /// when the grid would hold more than [`MAX_DESIGNS`] designs.
    pub(super) fn count_axis(&self, n: usize, at: usize, key: &str) -> Result<(), InputError> {
        let size = self.designs.get().checked_mul(n as u64).filter(|&d| d <= MAX_DESIGNS);
        match size {
            Some(d) => {
                self.designs.set(d);
                Ok(())
            }
            None => Err(self.err(
                at,
                key,
                format!("with its {n} values the grid holds more than {MAX_DESIGNS} designs"),
            )),
        }
    }
}
