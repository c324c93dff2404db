//! The sweep's CSV: one row per point, every measurement and error as a plain number.

use super::report::{COLUMNS, Row, TimeBase};

fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_owned()
    }
}

fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        String::new()
    }
}

pub fn csv(device: &str, ref_rsm: u32, time: TimeBase, rows: &[Row]) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for r in rows {
        let p = &r.point;
        let steps: Vec<String> = r
            .steps
            .iter()
            .map(|(n, ms)| format!("{n}={ms:.3}"))
            .collect();
        let fields = [
            csv_field(device),
            p.size.0.to_string(),
            p.size.1.to_string(),
            p.rsm.to_string(),
            format!("{}", p.radius),
            format!("{:.3}", r.radius_texels),
            p.sampler.name().to_owned(),
            p.vpl.to_string(),
            if p.interp { "on" } else { "off" }.to_owned(),
            r.factor.to_string(),
            r.warmup.to_string(),
            r.reps.to_string(),
            num(r.indirect_ms.median),
            num(r.indirect_ms.min),
            num(r.indirect_ms.max),
            num(r.frame_gpu_ms),
            num(r.indirect_wall_ms),
            num(r.baseline_wall_ms),
            time.name().to_owned(),
            num(r.frame_wall_ms.median),
            num(r.frame_wall_ms.min),
            num(r.frame_wall_ms.max),
            r.recomputed.map_or(String::new(), num),
            num(r.err_indirect_full),
            num(r.err_final_full),
            num(r.err_indirect_whole),
            num(r.err_final_whole),
            r.ref_pixels.to_string(),
            ref_rsm.to_string(),
            r.pareto_indirect.to_string(),
            r.pareto_final.to_string(),
            csv_field(&steps.join(";")),
        ];
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}
