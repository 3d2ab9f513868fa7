//! Times the pieces of one LTC frame at 1280x720 (default scene): the headless renderer's
//! prepare, draw, and draw + read back.
fn main() {
    let r = polylight_gpu::GpuRenderer::new().expect("an adapter");
    println!("{}", r.adapter_name());
    let scene = polylight_render::Scene::default_scene();
    let ms = |t: std::time::Instant, n: u32| t.elapsed().as_secs_f64() * 1000.0 / f64::from(n);
    let t = std::time::Instant::now();
    for _ in 0..5 {
        let _f = r.prepare(&scene, 1280, 720).expect("prepare");
    }
    println!("prepare {:.2} ms", ms(t, 5));
    let f = r.prepare(&scene, 1280, 720).expect("prepare");
    f.draw().expect("draw");
    let t = std::time::Instant::now();
    for _ in 0..5 {
        f.draw().expect("draw");
    }
    println!("draw {:.2} ms", ms(t, 5));
    let t = std::time::Instant::now();
    for _ in 0..5 {
        f.draw_and_read_back().expect("read back");
    }
    println!("draw + read back {:.2} ms", ms(t, 5));
}
