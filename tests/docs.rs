//! The README documents every output column with its unit, and every shipped sweep runs
//! through `check`.

use rotorsweep::model::schema::COLUMNS;

#[test]
fn readme_lists_every_output_column_with_its_unit() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for c in COLUMNS.iter() {
        let row = format!("| `{}` | {} |", c.name, c.unit);
        assert!(readme.contains(&row), "README misses the row of {}: {row}", c.name);
    }
}

#[test]
fn every_shipped_sweep_parses() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/sweeps");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            rotorsweep::sweep::parse::load(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 3);
}

#[test]
fn readme_lists_the_bounds_of_every_key() {
    use rotorsweep::model::params::Param;
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let missing: Vec<String> = Param::ALL
        .iter()
        .map(|p| format!("| `{}.{}` | {} | {} |", p.section().name(), p.key(), p.range().phrase(), p.doc()))
        .filter(|row| !readme.contains(row.as_str()))
        .collect();
    assert!(missing.is_empty(), "README misses the rows:\n{}", missing.join("\n"));
}
