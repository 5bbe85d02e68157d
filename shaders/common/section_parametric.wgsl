// Section loads of the parametric polar: the `None` arm of `cpu::polar::section`. The
// kernel is composed with this snippet or with `section_table.wgsl` (a tabulated polar),
// never both, so each pipeline compiles one polar only.
// The parametric polar depends on neither the Reynolds number `re` nor the airfoils
// `foil` of a blade table.
fn section_polar(d: Design, foil: Foil, alpha: f32, mach: f32, re: f32) -> SectionLoads {
    return polar(d.polar, alpha, mach);
}
