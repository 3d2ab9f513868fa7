//! scratch
mod common;
use glam::DVec3;
use polylight::{Polygon, Sides};
use polylight::polygon::form_factor;

#[test]
fn scratch() {
    let (x0, x1, y0, y1, h) = (5.0, 5.1, -7.0, -6.95, 1.0);
    let v = [DVec3::new(x0, y0, h), DVec3::new(x0, y1, h), DVec3::new(x1, y1, h), DVec3::new(x1, y0, h)];
    let p = Polygon::new(&v).unwrap();
    let ff = form_factor(&p, Sides::One);
    let q = common::form_factor_by_area(&v, DVec3::new(5.05, -6.975, 1.0));
    println!("contour {ff:.16e} area {q:.16e} rel {:e}", ff/q - 1.0);
}
