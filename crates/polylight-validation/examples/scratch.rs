use polylight::{LtcTable, Polygon, Sides, shade, shade::SpecularLobe};
use polylight_reference::*;
use polylight_validation::*;
use glam::DVec3;
fn main() {
    let published = load_published_table(&published_table_path().unwrap()).unwrap();
    let a = 1000.0;
    let quad = [DVec3::new(-a,-a,1.0), DVec3::new(a,-a,1.0), DVec3::new(a,a,1.0), DVec3::new(-a,a,1.0)];
    let p = Polygon::new(&quad).unwrap();
    for (name, table) in [("ours", LtcTable::ggx()), ("pub", &published)] {
    println!("{name}: albedo(table)/albedo(ref)-1 worst over f0, then LTC mass above horizon (min over f0)");
    for &theta in &[0.0f64, 30.0, 45.0, 60.0, 70.0, 75.0, 80.0, 85.0, 88.0, 89.0] {
        let mut line = format!("theta {theta:4}: ");
        let mut line2 = String::new();
        for &alpha in &[0.02f64, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0] {
            let t = theta.to_radians(); let v = DVec3::new(t.sin(), 0.0, t.cos());
            let mut worst: f64 = 0.0; let mut mass: f64 = 1.0;
            for &f0 in &[0.04, 0.5, 1.0] {
                let lobe = SpecularLobe::new(table, alpha, f0, v);
                let s = shade(table, alpha, f0, v, &p, Sides::Two).specular;
                let r = directional_albedo(alpha, v, f0, 1<<18, 7).unwrap();
                let rel = (lobe.albedo - r.mean)/r.mean;
                if rel.abs() > worst.abs() { worst = rel; }
                mass = mass.min(s / lobe.albedo);
            }
            line += &format!("{:+7.3}% ", 100.0*worst);
            line2 += &format!("{:7.4} ", mass);
        }
        println!("{line} | {line2}");
    }}
}
