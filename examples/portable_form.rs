//! A model's portable form: derive once (Symbolica), write the right-hand
//! side and Jacobian as JSON, read them back and compile them without
//! Symbolica (to machine code, by Cranelift), then call them side by side
//! with the generated module of the same model and with the tapes'
//! interpreter, and time all three (what `pendula chart` does for a model
//! the binary holds no module of).
//!
//! `cargo run --release --example portable_form` (model 2, exact equations).
use pendula::System;
use pendula::compile::portable::PortableModel;
use pendula::generated::spring_body_ellipse_exact as generated;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

fn main() -> pendula::Result<()> {
    let file =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("derivations/spring_body_ellipse.toml");
    let model = pendula::Model::load(&file)?;
    let d = pendula::derive(&model, "exact", 0)?;
    let json = serde_json::to_string(&PortableModel::new(&d, None, None)).expect("serialises");
    let back: PortableModel = serde_json::from_str(&json).expect("reads back");
    let start = Instant::now();
    let compiled = back.compile().expect("compiles");
    let compile_ms = start.elapsed().as_secs_f64() * 1e3;
    println!(
        "portable form: {} bytes of JSON, parameters {:?}, compiled in {compile_ms:.2} ms (machine code: {})",
        json.len(),
        compiled.params(),
        compiled.is_native()
    );
    let p = [0.3, 0.5, 1.1, 2.0, 1.7, 0.4, 1.3, 6.0];
    let y = [0.1, 0.3, -0.2, 0.05, -0.1, 0.2];
    let mut sys = compiled.system(&p);
    let (mut jp, mut jg) = (vec![0.0; 36], vec![0.0; 36]);
    sys.jacobian(0.3, &y, &mut jp);
    generated::jacobian(0.3, &y, &p, &mut jg);
    let diff = jp
        .iter()
        .zip(&jg)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("largest Jacobian difference from the generated module: {diff:.1e}");
    let calls = 1_000_000;
    let time = |f: &mut dyn FnMut(f64)| {
        let start = Instant::now();
        for i in 0..calls {
            f(black_box(0.3 + i as f64 * 1e-9));
        }
        start.elapsed().as_secs_f64() / calls as f64 * 1e9
    };
    let mut interpreted = compiled.interpreted().system(&p);
    let mut out = vec![0.0; 36];
    let portable = time(&mut |t| sys.jacobian(t, black_box(&y), &mut out));
    let slow = time(&mut |t| interpreted.jacobian(t, black_box(&y), &mut out));
    let native = time(&mut |t| generated::jacobian(t, black_box(&y), &p, &mut out));
    println!(
        "Jacobian: portable {portable:.0} ns (interpreted {slow:.0} ns), generated {native:.0} ns a call"
    );
    Ok(())
}
