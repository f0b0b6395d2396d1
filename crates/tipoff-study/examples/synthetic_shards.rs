//! Synthetic shard files for scale measurements of a study too large to launch here:
//! `cargo run --release -p tipoff-study --example synthetic_shards -- STUDY OUT N [SKIP]`
//! writes, for every point of STUDY that launches (the first index of each key), the record a
//! shard would write -- the real key, index, axes, parameters and derived quantities, and the
//! outputs of one real launch of the first point -- into `OUT/points.K-of-N.jsonl` for
//! `K = index % N`. Shards listed in SKIP (comma-separated) get no file, to measure a merge
//! with missing points. Then `sweep merge STUDY --out OUT` merges them (timed in
//! studies/README.md, "On a cluster"). The outputs are not those of the points: never use
//! these tables for anything but timing.

use std::collections::HashSet;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::time::Instant;

use tipoff_study::record::derived;
use tipoff_study::run::{compute, shard};
use tipoff_study::{Evaluate, Plan, Solver};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [study, out, n, rest @ ..] = args.as_slice() else {
        return Err("usage: synthetic_shards STUDY OUT N [SKIP,SKIP,...]".into());
    };
    let n: usize = n.parse()?;
    let skip: HashSet<usize> = rest
        .first()
        .map(|s| s.split(',').filter_map(|k| k.parse().ok()).collect())
        .unwrap_or_default();
    let t = Instant::now();
    let plan = Plan::from_file(&PathBuf::from(study))?;
    eprintln!(
        "plan: {} points, {:.2} s",
        plan.len(),
        t.elapsed().as_secs_f64()
    );
    let t = Instant::now();
    let keys: Vec<String> = plan.points.iter().map(|p| Solver.key(p)).collect();
    let first = shard::first_of_key(&keys);
    eprintln!("keys: {:.2} s", t.elapsed().as_secs_f64());
    let template = compute(&plan, &plan.points[0], &keys[0]);
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out)?;
    let mut files: Vec<Option<BufWriter<std::fs::File>>> = (0..n)
        .map(|k| {
            let s = shard::Shard::new(k, n).expect("k < n");
            (!skip.contains(&k))
                .then(|| std::fs::File::create(out.join(s.points_file())).map(BufWriter::new))
                .transpose()
        })
        .collect::<Result<_, _>>()?;
    let t = Instant::now();
    let mut written = 0usize;
    for (i, pt) in plan.points.iter().enumerate() {
        let Some(f) = files[i % n].as_mut().filter(|_| first[i] == i) else {
            continue;
        };
        let mut rec = template.clone();
        rec.key = keys[i].clone();
        rec.index = i;
        rec.axes = plan
            .axes
            .iter()
            .zip(&pt.coords)
            .map(|(a, &c)| (a.name.clone(), a.values[c].label()))
            .collect();
        rec.params = serde_json::value::RawValue::from_string(pt.params_json.clone())?;
        rec.derived = derived(&pt.params);
        serde_json::to_writer(&mut *f, &rec)?;
        f.write_all(b"\n")?;
        written += 1;
    }
    for f in files.iter_mut().flatten() {
        f.flush()?;
    }
    eprintln!(
        "wrote {written} records into {} shard files in {:.2} s",
        n - skip.len(),
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
