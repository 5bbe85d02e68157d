//! `rotorsweep check`: what a sweep file asks for, without running it.

use crate::gpu::reduce::DeviceReduction;
use crate::gpu::shader::Kernel;
use crate::model::mode::Mode;
use crate::model::options::Control;
use crate::model::spelling::Spelled;
use crate::reduce::power_curve::PowerCurves;
use crate::run::MAX_CURVES;
use crate::sweep::Sweep;
use std::fmt::Write;

pub mod estimate;

/// The note that a forward-flight (or mission) sweep has more radial stations than the GPU
/// path's forward kernel takes; empty otherwise.
fn gpu_forward_limit(s: &Sweep) -> String {
    let max = crate::gpu::layout::MAX_FORWARD_STATIONS;
    if s.options.radial_stations as usize > max {
        format!("; CPU path only (the GPU path takes at most {max} radial stations in forward flight)")
    } else {
        String::new()
    }
}

/// A human-readable account of the sweep: grid size, axes, control, estimated work.
pub fn report(s: &Sweep) -> String {
    let mut t = String::new();
    let n = s.len();
    let mode = match &s.mode {
        Mode::Mission(m) => format!(
            "mode mission: hover and {} cruise point(s) at mu {}, inflow {}, {} azimuth stations, propulsive trim{}",
            m.cruise.len(),
            m.cruise.iter().map(|c| c.advance_ratio.to_string()).collect::<Vec<_>>().join(", "),
            m.forward.inflow.key(),
            m.forward.azimuth_stations,
            gpu_forward_limit(s)
        ),
        Mode::Hover => "mode hover".to_string(),
        Mode::Forward(f) => format!(
            "mode forward, inflow {}, {} azimuth stations, {}{}",
            f.inflow.key(),
            f.azimuth_stations,
            if f.propulsive { "propulsive trim" } else { "disk angle given" },
            gpu_forward_limit(s)
        ),
    };
    let _ = writeln!(t, "{}: \"{}\" ({mode}), valid", s.path.display(), s.name);
    let _ = writeln!(t, "designs: {n}");
    let _ = writeln!(t, "axes (canonical order, last fastest):");
    if s.axes.is_empty() {
        let _ = writeln!(t, "  none (a single design)");
    }
    for a in &s.axes {
        let _ = writeln!(
            t,
            "  {}.{}: {} values, {} .. {}",
            a.param.section().name(),
            a.param.key(),
            a.values.len(),
            a.values[0],
            a.values[a.values.len() - 1]
        );
    }
    let control = match s.options.control {
        Control::Trim(p) if s.mode != Mode::Hover => {
            format!("trim collective and cyclic to {}", p.key())
        }
        Control::Trim(p) => format!("trim collective to {}", p.key()),
        Control::FixedCollective => "fixed collective_deg (no trim)".into(),
    };
    let _ = writeln!(t, "control: {control}; {} radial stations", s.options.radial_stations);
    let _ = writeln!(
        t,
        "outputs: points.csv {}, top {} by {}:{}, {} heatmap(s) and line chart(s)",
        if s.output.points { "on" } else { "off" },
        s.output.top,
        if s.output.maximize { "max" } else { "min" },
        s.output.objective,
        s.output.heatmaps.len()
    );
    if let Some(kernel) = Kernel::of(&s.mode) {
        let on_host = if PowerCurves::new(s, MAX_CURVES).is_some() {
            Some("the power curves along advance_ratio need every record")
        } else if DeviceReduction::plan(s, kernel, u64::MAX).is_none() {
            Some("more constraints or maps than the device takes")
        } else {
            None
        };
        let _ = writeln!(
            t,
            "reductions on the GPU path: {}",
            match on_host {
                None => "on the device (only reduced data is read back)".to_string(),
                Some(why) => format!("on the host ({why})"),
            }
        );
    }
    if s.output.points && n > s.output.max_points {
        let _ = writeln!(
            t,
            "warning: {n} designs exceed output.max_points = {}: `run` will refuse",
            s.output.max_points
        );
    }
    let e = estimate::estimate(s);
    let _ = writeln!(
        t,
        "work per design: {}",
        match &s.mode {
            Mode::Mission(m) => format!(
                "{} annulus solves (hover) and {} x {} x {} blade elements (cruise)",
                s.options.radial_stations,
                m.cruise.len(),
                s.options.radial_stations,
                m.forward.azimuth_stations
            ),
            Mode::Hover => format!("{} annulus solves", s.options.radial_stations),
            Mode::Forward(f) =>
                format!("{} x {} blade elements", s.options.radial_stations, f.azimuth_stations),
        }
    );
    let _ = writeln!(
        t,
        "estimated time on the CPU path: {} ({:.0} designs/s on {} threads, from {} of its designs timed in {}; a hardware GPU, which `run` uses where there is one, is faster: `rotorsweep bench` compares)",
        estimate::duration(e.run_s),
        e.designs_per_s,
        rayon::current_num_threads(),
        e.designs,
        estimate::duration(e.calibration_s),
    );
    t
}
