// Section loads of the parametric polar: the `None` arm of `cpu::polar::section`. The
// kernel is composed with this snippet or with `section_table.wgsl` (a tabulated polar),
// never both, so each pipeline compiles one polar only.
// The parametric polar does not depend on the Reynolds number `re`.
fn section_polar(d: Design, alpha: f32, mach: f32, re: f32) -> SectionLoads {
    return polar(d.polar, alpha, mach);
}
