//! The sweep-file spellings of the enums, one table per enum: the parser reads them,
//! outputs and messages write them, from the same table.

/// An enum spelled in sweep files and outputs.
pub trait Spelled: Copy + PartialEq + 'static {
    /// Every value with its spelling, in the order messages list them.
    const SPELLINGS: &'static [(&'static str, Self)];

    /// The spelling of `self` (its sweep-file key).
    fn key(self) -> &'static str {
        Self::SPELLINGS.iter().find(|(_, v)| *v == self).map(|(s, _)| *s).expect("every value is spelled")
    }

    /// The value spelled `s`.
    fn from_key(s: &str) -> Option<Self> {
        Self::SPELLINGS.iter().find(|(name, _)| *name == s).map(|(_, v)| *v)
    }

    /// The spellings as a message lists them: `"a", "b" or "c"`.
    fn expected() -> String {
        expected(Self::SPELLINGS)
    }
}

/// The spellings of `table` as a message lists them: `"a", "b" or "c"`.
pub fn expected<T>(table: &[(&str, T)]) -> String {
    let quoted: Vec<String> = table.iter().map(|(s, _)| format!("\"{s}\"")).collect();
    match quoted.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_read_as_a_sentence() {
        assert_eq!(expected(&[("a", 1)]), "\"a\"");
        assert_eq!(expected(&[("a", 1), ("b", 2)]), "\"a\" or \"b\"");
        assert_eq!(expected(&[("a", 1), ("b", 2), ("c", 3)]), "\"a\", \"b\" or \"c\"");
    }
}
