use std::path::PathBuf;
fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let sc = trackdyn::scenario::Scenario::load(&PathBuf::from(&args[1]), &args[2..])?;
    let model = sc.build()?;
    let out = trackdyn::simulation::simulate(&model, &sc.title, &mut |_| {})?;
    println!("{}", serde_json::to_string(&out.summary)?);
    let h = &out.history;
    let mut w = csv::Writer::from_path("/tmp/hist.csv")?;
    w.write_record(&h.names)?;
    for row in h.data.rows() {
        w.write_record(row.iter().map(|v| format!("{v:e}")))?;
    }
    Ok(())
}
