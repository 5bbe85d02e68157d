//! Reading a named value (output column or input parameter) of one evaluated design.

use crate::model::params::Param;
use crate::model::schema;
use crate::model::schema::DesignResult;
use crate::sweep::Sweep;

/// Where a named value comes from.
#[derive(Clone, Copy)]
pub enum ValueSource {
    /// An output column.
    Output(fn(&DesignResult) -> Option<f64>),
    /// An input parameter (axis or scalar).
    Input(Param),
}

impl ValueSource {
    /// Resolves a column or parameter name (validated when the sweep was parsed).
    pub fn resolve(name: &str) -> ValueSource {
        if let Some(c) = schema::find(name) {
            return ValueSource::Output(c.get);
        }
        let p = Param::ALL.iter().copied().find(|p| p.key() == name);
        ValueSource::Input(p.unwrap_or_else(|| panic!("column {name} was validated at parse time")))
    }

    /// The value for design `index` with result `r`; `None` when empty or non-finite.
    pub fn value(&self, sweep: &Sweep, index: u64, r: &DesignResult) -> Option<f64> {
        let v = match self {
            ValueSource::Output(get) => get(r),
            ValueSource::Input(p) => Some(match sweep.axis(*p) {
                Some((pos, axis)) => axis.values[sweep.axis_digit(index, pos)],
                None => sweep.base[p.index()],
            }),
        };
        v.filter(|v| v.is_finite())
    }
}
