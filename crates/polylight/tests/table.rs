//! LTC tables: the `.pltc` format (layout, round trip, every corruption), the shader-exact
//! bilinear lookup, and the shipped GGX table's contents.

mod common;

use glam::{DMat3, DVec3};
use polylight::brdf::{Ggx, schlick_weight};
use polylight::fit::lobe_albedo;
use polylight::table::{CHANNELS, COS_THETA_MIN, MAGIC, TableError, VERSION, cell_coords};
use polylight::{LtcTable, TableEntry};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const HEADER_LEN: usize = 40;

fn random_table(size: usize, seed: u64) -> LtcTable {
    let mut rng = Pcg64::seed_from_u64(seed);
    let cells = (0..size * size)
        .map(|_| TableEntry {
            m_inv: [
                rng.random_range(0.1..2.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(0.1..2.0),
            ],
            norm: rng.random_range(0.2..1.0),
            fresnel: rng.random_range(0.0..0.2),
        })
        .collect();
    LtcTable::new(size, cells, "test table, ünïcode provenance".to_owned()).expect("valid table")
}

/// CRC-32 (ISO-HDLC: reflected polynomial 0xEDB88320, initial and final xor 0xFFFFFFFF),
/// bit by bit: an independent implementation of the checksum the format names.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xFFFF_FFFFu32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}

fn f32_at(bytes: &[u8], at: usize) -> f32 {
    f32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}

/// Rewrites the header checksum so that a deliberate payload edit passes the CRC check.
fn fix_crc(bytes: &mut [u8]) {
    let crc = crc32(&bytes[HEADER_LEN..]);
    bytes[36..40].copy_from_slice(&crc.to_le_bytes());
}

fn with_u32(bytes: &[u8], at: usize, value: u32) -> Vec<u8> {
    let mut b = bytes.to_vec();
    b[at..at + 4].copy_from_slice(&value.to_le_bytes());
    b
}

// ------------------------------------------------------------------------------------------
// Format
// ------------------------------------------------------------------------------------------

#[test]
fn crc32_implementation_matches_the_standard_check_value() {
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926, "CRC-32/ISO-HDLC check value");
}

/// The bytes follow the documented layout, read here field by field at the documented offsets.
#[test]
fn bytes_follow_the_documented_layout() {
    let table = random_table(8, 1);
    let bytes = table.to_bytes();
    let provenance = table.provenance().as_bytes();
    assert_eq!(&bytes[0..8], &MAGIC, "magic");
    assert_eq!(&MAGIC, b"PLTCTAB\0");
    assert_eq!(u32_at(&bytes, 8), VERSION, "version");
    assert_eq!(u32_at(&bytes, 12), 8, "size");
    assert_eq!(u32_at(&bytes, 16), CHANNELS as u32, "channels");
    assert_eq!(u32_at(&bytes, 20), 1, "parametrisation");
    assert_eq!(f32_at(&bytes, 24), Ggx::ALPHA_MIN as f32, "alpha clamp");
    assert_eq!(f32_at(&bytes, 28), COS_THETA_MIN as f32, "cos theta of the last row");
    assert_eq!(u32_at(&bytes, 32) as usize, provenance.len(), "provenance length");
    assert_eq!(u32_at(&bytes, 36), crc32(&bytes[HEADER_LEN..]), "CRC-32 of everything after the header");
    assert_eq!(&bytes[HEADER_LEN..HEADER_LEN + provenance.len()], provenance, "provenance");
    let cells_at = HEADER_LEN + provenance.len();
    assert_eq!(bytes.len(), cells_at + 8 * 8 * CHANNELS * 4, "total length");
    for (index, cell) in table.cells().enumerate() {
        let channels = [cell.m_inv[0], cell.m_inv[1], cell.m_inv[2], cell.m_inv[3], cell.norm, cell.fresnel];
        for (k, want) in channels.iter().enumerate() {
            let got = f32_at(&bytes, cells_at + (index * CHANNELS + k) * 4);
            assert_eq!(got.to_bits(), want.to_bits(), "cell {index} channel {k}");
        }
        // Cell order a + t * size.
        assert_eq!(cell, table.cell(index % 8, index / 8), "cell order");
    }
}

#[test]
fn round_trip_is_exact() {
    for (size, seed) in [(8, 2), (13, 3), (64, 4)] {
        let table = random_table(size, seed);
        let bytes = table.to_bytes();
        let back = LtcTable::from_bytes(&bytes).expect("round trip");
        assert_eq!(back, table, "size {size}: table changed in the round trip");
        assert_eq!(back.to_bytes(), bytes, "size {size}: bytes changed in the round trip");
    }
    // Through a file.
    let table = random_table(8, 5);
    let path = std::env::temp_dir().join(format!("polylight-table-test-{}.pltc", std::process::id()));
    table.write(&path).expect("write");
    let back = LtcTable::read(&path);
    std::fs::remove_file(&path).expect("clean up");
    assert_eq!(back.expect("read"), table);
    let missing = std::env::temp_dir().join("polylight-no-such-dir").join("t.pltc");
    match LtcTable::read(&missing) {
        Err(e @ TableError::Io { .. }) => {
            assert!(e.to_string().contains("t.pltc"), "message does not name the file: {e}")
        }
        other => panic!("reading a missing file: {other:?}"),
    }
}

/// Every prefix of a valid file is an error naming the expected and found lengths, never a
/// panic or a table.
#[test]
fn every_truncation_is_an_error() {
    let bytes = random_table(8, 6).to_bytes();
    for len in 0..bytes.len() {
        match LtcTable::from_bytes(&bytes[..len]) {
            Err(TableError::Truncated { expected, found }) => {
                assert_eq!(found, len, "prefix {len}: found");
                let want = if len < HEADER_LEN { HEADER_LEN } else { bytes.len() };
                assert_eq!(expected, want, "prefix {len}: expected");
            }
            other => panic!("prefix of {len} of {} bytes: {other:?}", bytes.len()),
        }
    }
}

#[test]
fn trailing_bytes_are_an_error() {
    let mut bytes = random_table(8, 7).to_bytes();
    for extra in [1usize, 4, 100] {
        let mut b = bytes.clone();
        b.extend(std::iter::repeat_n(0u8, extra));
        {
            let r = LtcTable::from_bytes(&b);
            assert!(matches!(r, Err(TableError::TrailingBytes(n)) if n == extra), "{extra} trailing bytes: {r:?}");
        }
    }
    // A provenance length one too small leaves one byte over.
    let len = u32_at(&bytes, 32);
    bytes = with_u32(&bytes, 32, len - 1);
    {
        let r = LtcTable::from_bytes(&bytes);
        assert!(matches!(r, Err(TableError::TrailingBytes(1))), "short provenance length: {r:?}");
    }
}

/// Any byte changed after the header (provenance or cells), or in the checksum field itself,
/// is caught by the CRC.
#[test]
fn every_flipped_payload_byte_fails_the_checksum() {
    let bytes = random_table(8, 8).to_bytes();
    let crc = u32_at(&bytes, 36);
    for at in (HEADER_LEN..bytes.len()).chain(36..40) {
        for flip in [0x01u8, 0x80, 0xFF] {
            let mut b = bytes.clone();
            b[at] ^= flip;
            match LtcTable::from_bytes(&b) {
                Err(TableError::Checksum { expected, found }) => {
                    assert_eq!(expected, u32_at(&b, 36), "byte {at}: expected is the header's CRC");
                    assert_eq!(found, crc32(&b[HEADER_LEN..]), "byte {at}: found is the payload's CRC");
                    if at >= HEADER_LEN {
                        assert_eq!(expected, crc);
                    }
                }
                other => panic!("byte {at} xor {flip:#04x}: {other:?}"),
            }
        }
    }
}

#[test]
fn bad_header_fields_are_named() {
    let bytes = random_table(8, 9).to_bytes();
    let mut b = bytes.clone();
    b[0] = b'X';
    {
        let r = LtcTable::from_bytes(&b);
        assert!(matches!(r, Err(TableError::Magic(m)) if m == *b"XLTCTAB\0"), "bad magic: {r:?}");
    }
    for version in [0, 2, u32::MAX] {
        {
            let r = LtcTable::from_bytes(&with_u32(&bytes, 8, version));
            assert!(matches!(r, Err(TableError::Version(v)) if v == version), "version {version}: {r:?}");
        }
    }
    for size in [0, 7, 257, u32::MAX] {
        let e = LtcTable::from_bytes(&with_u32(&bytes, 12, size));
        assert!(matches!(e, Err(TableError::Size(s)) if s == u64::from(size)), "size {size}: {e:?}");
    }
    // A valid size that disagrees with the data is a length error.
    {
        let r = LtcTable::from_bytes(&with_u32(&bytes, 12, 9));
        assert!(matches!(r, Err(TableError::Truncated { .. })), "size 9: {r:?}");
    }
    for (at, value, what) in
        [(16, 5, "channels"), (16, 7, "channels"), (20, 0, "parametrisation"), (20, 2, "parametrisation")]
    {
        match LtcTable::from_bytes(&with_u32(&bytes, at, value)) {
            Err(e @ TableError::Layout(_)) => {
                assert!(e.to_string().contains(&value.to_string()), "{what} {value}: {e}")
            }
            other => panic!("{what} {value}: {other:?}"),
        }
    }
}

/// The doc of `from_bytes` promises to check every header field; the alpha clamp (offset 24)
/// and the last row's cos theta (offset 28) describe how the cells were fitted, so a file
/// written with other values must not load as if they matched.
#[test]
fn fit_parameters_in_the_header_are_checked() {
    let bytes = random_table(8, 10).to_bytes();
    for (at, value, what) in
        [(24, 1e-3f32, "alpha clamp"), (28, 1e-2f32, "last row cos theta"), (24, f32::NAN, "alpha clamp")]
    {
        let mut b = bytes.clone();
        b[at..at + 4].copy_from_slice(&value.to_le_bytes());
        let got = LtcTable::from_bytes(&b);
        assert!(got.is_err(), "header {what} = {value} (this build uses {}) was accepted", f32_at(&bytes, at));
    }
}

#[test]
fn non_finite_cells_and_bad_provenance_are_named() {
    let table = random_table(8, 11);
    let bytes = table.to_bytes();
    let cells_at = HEADER_LEN + table.provenance().len();
    for (cell, channel, value) in [(0, 0, f32::NAN), (37, 4, f32::INFINITY), (63, 5, f32::NEG_INFINITY)] {
        let mut b = bytes.clone();
        let at = cells_at + (cell * CHANNELS + channel) * 4;
        b[at..at + 4].copy_from_slice(&value.to_le_bytes());
        fix_crc(&mut b);
        match LtcTable::from_bytes(&b) {
            Err(e @ TableError::NotFinite { .. }) => {
                assert!(
                    matches!(e, TableError::NotFinite { cell: c, channel: k } if c == cell && k == channel),
                    "{e:?}"
                );
                assert!(e.to_string().contains(&format!("cell {cell} channel {channel}")), "message: {e}");
            }
            other => panic!("cell {cell} channel {channel} = {value}: {other:?}"),
        }
    }
    let mut b = bytes.clone();
    b[HEADER_LEN] = 0xFF; // never valid in UTF-8
    fix_crc(&mut b);
    {
        let r = LtcTable::from_bytes(&b);
        assert!(matches!(r, Err(TableError::Provenance)), "invalid UTF-8 provenance: {r:?}");
    }
}

#[test]
fn ltc_table_new_validates() {
    let cell = TableEntry { m_inv: [1.0, 0.0, 0.0, 1.0], norm: 1.0, fresnel: 0.0 };
    let e = LtcTable::new(7, vec![cell; 49], String::new());
    assert!(matches!(e, Err(TableError::Size(7))), "size 7: {e:?}");
    let e = LtcTable::new(257, vec![cell; 257 * 257], String::new());
    assert!(matches!(e, Err(TableError::Size(257))), "size 257: {e:?}");
    let e = LtcTable::new(8, vec![cell; 63], String::new());
    assert!(matches!(e, Err(TableError::CellCount { expected: 64, found: 63 })), "63 cells: {e:?}");
    let mut cells = vec![cell; 64];
    cells[9].fresnel = f32::NAN;
    let e = LtcTable::new(8, cells, String::new());
    assert!(matches!(e, Err(TableError::NotFinite { cell: 9, channel: 5 })), "NaN fresnel in cell 9: {e:?}");
    let e = LtcTable::new(8, vec![cell; 64], String::new());
    assert!(e.is_ok(), "valid table: {e:?}");
}

// ------------------------------------------------------------------------------------------
// Lookup
// ------------------------------------------------------------------------------------------

fn channels(e: TableEntry) -> [f32; 6] {
    [e.m_inv[0], e.m_inv[1], e.m_inv[2], e.m_inv[3], e.norm, e.fresnel]
}

/// The four corners are hit exactly (every step of the texel arithmetic is exact there).
/// Other texel centres are hit to within the f32 rounding of the texel coordinate, because
/// `a / (size - 1)` and `cos = 1 - (t / (size - 1))^2` are not exact in f32: the rounding of
/// `cos` (up to 2^-25 near 1) becomes `(size - 1) 2^-25 / (2 v)` texels through the square
/// root (6e-5 texels at t = 1 in a 64 table), plus a few 2^-24 (size) from the other steps.
/// The weight error times the largest difference to a neighbour bounds the lookup's error.
#[test]
fn lookup_at_texel_centres_returns_the_cell() {
    for size in [8usize, 64] {
        let table = random_table(size, 12);
        let last = size - 1;
        for (r, c, a, t) in [(0.0, 1.0, 0, 0), (1.0, 1.0, last, 0), (0.0, 0.0, 0, last), (1.0, 0.0, last, last)] {
            assert_eq!(table.lookup(r, c), table.cell(a, t), "size {size}: corner ({a}, {t})");
        }
        let mut worst: f64 = 0.0;
        for t in 0..size {
            for a in 0..size {
                let r = a as f32 / last as f32;
                let v = t as f32 / last as f32;
                let got = channels(table.lookup(r, 1.0 - v * v));
                let want = channels(table.cell(a, t));
                // The largest difference to a neighbouring cell bounds what a weight error costs.
                let mut spread = [0.0f32; 6];
                for (da, dt) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1), (1, 1), (-1, -1), (1, -1), (-1, 1)] {
                    let (na, nt) = (a as i64 + da, t as i64 + dt);
                    if (0..size as i64).contains(&na) && (0..size as i64).contains(&nt) {
                        let n = channels(table.cell(na as usize, nt as usize));
                        for k in 0..6 {
                            spread[k] = spread[k].max((n[k] - want[k]).abs());
                        }
                    }
                }
                let texels = if t == 0 { 0.0 } else { last as f64 * 2f64.powi(-25) / (2.0 * f64::from(v)) }
                    + 4.0 * size as f64 * 2f64.powi(-24);
                for k in 0..6 {
                    let err = f64::from((got[k] - want[k]).abs());
                    let allowed = f64::from(spread[k]) * texels + f64::from(want[k].abs()) * 2f64.powi(-23);
                    worst = worst.max(err / f64::from(spread[k]).max(1e-30) / texels);
                    assert!(
                        err <= allowed,
                        "size {size}, cell ({a}, {t}) channel {k}: lookup {} vs cell {}",
                        got[k],
                        want[k]
                    );
                }
            }
        }
        println!("size {size}: texel-centre lookup errors reach {worst:.2} of the f32 coordinate bound");
    }
}

/// Between centres the lookup is the bilinear mix of the four surrounding cells, checked
/// against an f64 bilinear interpolation at texel coordinates `x = roughness (size - 1)`,
/// `y = sqrt(1 - cos) (size - 1)`; and a table whose channels are bilinear functions of
/// `(a, t)` is reproduced exactly (up to f32 rounding) everywhere.
#[test]
fn lookup_between_centres_is_bilinear() {
    let size = 8;
    let table = random_table(size, 13);
    let last = (size - 1) as f64;
    let mut rng = Pcg64::seed_from_u64(14);
    for _ in 0..20_000 {
        let (r, c): (f32, f32) = (rng.random(), rng.random());
        let x = f64::from(r) * last;
        let y = (1.0 - f64::from(c)).sqrt() * last;
        let (x0, y0) = ((x.floor() as usize).min(size - 2), (y.floor() as usize).min(size - 2));
        let (fx, fy) = (x - x0 as f64, y - y0 as f64);
        let (c00, c10, c01, c11) = (
            channels(table.cell(x0, y0)),
            channels(table.cell(x0 + 1, y0)),
            channels(table.cell(x0, y0 + 1)),
            channels(table.cell(x0 + 1, y0 + 1)),
        );
        let got = channels(table.lookup(r, c));
        for k in 0..6 {
            let v = |q: [f32; 6]| f64::from(q[k]);
            let want = (1.0 - fy) * ((1.0 - fx) * v(c00) + fx * v(c10)) + fy * ((1.0 - fx) * v(c01) + fx * v(c11));
            // f32 texel coordinates (about 1e-6 of a texel here) times the local slope, plus
            // the f32 rounding of the mix.
            let slope = [v(c10) - v(c00), v(c11) - v(c01), v(c01) - v(c00), v(c11) - v(c10)]
                .iter()
                .fold(0.0f64, |m, d| m.max(d.abs()));
            let allowed = slope * 4e-6 + 4e-7 * want.abs().max(1.0);
            assert!(
                (f64::from(got[k]) - want).abs() <= allowed,
                "lookup({r}, {c}) channel {k}: {} vs bilinear {want} (allowed {allowed:.1e})",
                got[k]
            );
        }
    }
    // Bilinear data: channel k = k + 0.5 a - 0.25 t + 0.125 k a t.
    let cells = (0..size * size)
        .map(|i| {
            let (a, t) = ((i % size) as f32, (i / size) as f32);
            let f = |k: f32| k + 0.5 * a - 0.25 * t + 0.125 * k * a * t;
            TableEntry { m_inv: [f(0.0), f(1.0), f(2.0), f(3.0)], norm: f(4.0), fresnel: f(5.0) }
        })
        .collect();
    let bilinear = LtcTable::new(size, cells, String::new()).expect("valid");
    for _ in 0..20_000 {
        let (r, c): (f32, f32) = (rng.random(), rng.random());
        let (x, y) = (f64::from(r) * last, (1.0 - f64::from(c)).sqrt() * last);
        let got = channels(bilinear.lookup(r, c));
        for (k, g) in got.iter().enumerate() {
            let k = k as f64;
            let want = k + 0.5 * x - 0.25 * y + 0.125 * k * x * y;
            assert!((f64::from(*g) - want).abs() <= 2e-5, "bilinear table at ({r}, {c}) channel {k}: {g} vs {want}");
        }
    }
}

#[test]
fn lookup_clamps_and_treats_nan_as_zero() {
    let table = random_table(8, 15);
    for c in [0.0f32, 0.3, 0.77, 1.0] {
        assert_eq!(table.lookup(-0.5, c), table.lookup(0.0, c), "roughness below 0, cos {c}");
        assert_eq!(table.lookup(f32::NEG_INFINITY, c), table.lookup(0.0, c));
        assert_eq!(table.lookup(1.7, c), table.lookup(1.0, c), "roughness above 1, cos {c}");
        assert_eq!(table.lookup(f32::INFINITY, c), table.lookup(1.0, c));
        assert_eq!(table.lookup(f32::NAN, c), table.lookup(0.0, c), "NaN roughness is 0");
    }
    for r in [0.0f32, 0.4, 1.0] {
        assert_eq!(table.lookup(r, 1.5), table.lookup(r, 1.0), "cos above 1");
        assert_eq!(table.lookup(r, -2.0), table.lookup(r, 0.0), "cos below 0");
        assert_eq!(table.lookup(r, f32::NAN), table.lookup(r, 0.0), "NaN cos is 0");
        assert_eq!(table.lookup(r, f32::INFINITY), table.lookup(r, 1.0));
    }
    let e = table.lookup(f32::NAN, f32::NAN);
    assert!(channels(e).iter().all(|x| x.is_finite()), "NaN inputs give {e:?}");
}

// ------------------------------------------------------------------------------------------
// The shipped table
// ------------------------------------------------------------------------------------------

#[test]
fn shipped_table_is_sane() {
    let table = LtcTable::ggx();
    assert_eq!(table.size(), 64);
    assert!(!table.provenance().is_empty(), "the shipped table names how it was made");
    let bytes = std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/tables/ggx_64.pltc")).expect("table file");
    assert_eq!(LtcTable::from_bytes(&bytes).expect("loads").to_bytes(), bytes, "the file round-trips");
    let (mut min_norm, mut max_norm, mut min_det) = (f32::INFINITY, 0.0f32, f64::INFINITY);
    for t in 0..64 {
        for a in 0..64 {
            let e = table.cell(a, t);
            let what = format!("cell ({a}, {t}) = {e:?}");
            assert!(channels(e).iter().all(|x| x.is_finite()), "{what}");
            let m = e.m_inv_matrix();
            let det = m.determinant();
            min_det = min_det.min(det);
            assert!(det > 0.0, "{what}: det M^-1 = {det}");
            assert_eq!(m.y_axis.y, 1.0, "{what}: M^-1 is normalised by its middle element");
            assert!(e.norm > 0.0 && e.norm <= 1.0, "{what}: norm");
            assert!(e.fresnel >= 0.0 && e.fresnel <= e.norm, "{what}: fresnel");
            min_norm = min_norm.min(e.norm);
            max_norm = max_norm.max(e.norm);
        }
    }
    println!("shipped table: norm in [{min_norm}, {max_norm}], smallest det M^-1 {min_det:.3e}");
}

/// `(norm, fresnel)` of the GGX lobe by graded Gauss-Legendre over the upper hemisphere, and
/// the difference to a coarser rule (the quadrature's own error estimate).
fn albedo_by_quadrature(g: Ggx, v: DVec3) -> ([f64; 2], f64) {
    let (theta_v, alpha) = (v.z.acos(), g.alpha());
    // Graded at the specular peak and at the horizon, where grazing lobes are squeezed and G2
    // rises steeply from 0.
    let thetas =
        common::graded_breaks(0.0, FRAC_PI_2, 8, &[(theta_v, alpha / 4.0), (FRAC_PI_2, (alpha / 4.0).min(1e-4))], &[]);
    let phis = common::graded_breaks(0.0, TAU, 16, &[(PI, (alpha * v.z.max(0.01) / 4.0).min(1e-3))], &[]);
    let integrate = |order: usize| {
        let rule = common::gauss_legendre(order);
        let (ts, ps) = (common::composite(&thetas, &rule), common::composite(&phis, &rule));
        let mut sum = [0.0; 2];
        for &(t, wt) in &ts {
            let w = wt * t.sin();
            for &(p, wp) in &ps {
                let l = common::direction(&DMat3::IDENTITY, t, p);
                let f = g.eval_cos(v, l) * w * wp;
                sum[0] += f;
                sum[1] += f * schlick_weight(v.dot((v + l).normalize()));
            }
        }
        sum
    };
    let (fine, coarse) = (integrate(9), integrate(6));
    (fine, (fine[0] - coarse[0]).abs().max((fine[1] - coarse[1]).abs()))
}

/// Cells of the 64x64 grid checked below: every third row and column, and the last row,
/// with their GGX lobe, view and reference `(norm, fresnel)` (computed once for both tests).
struct Reference {
    a: usize,
    t: usize,
    ggx: Ggx,
    view: DVec3,
    albedo: [f64; 2],
}

fn references() -> &'static [Reference] {
    static CELLS: std::sync::OnceLock<Vec<Reference>> = std::sync::OnceLock::new();
    CELLS.get_or_init(|| {
        let idx: Vec<usize> = (0..64).step_by(3).chain([63]).collect();
        let mut out = Vec::new();
        for &t in &idx {
            for &a in &idx {
                let c = cell_coords(64, a, t);
                let ggx = Ggx::from_roughness(c.roughness);
                let view = DVec3::new((1.0 - c.cos_theta * c.cos_theta).sqrt(), 0.0, c.cos_theta);
                let (albedo, quadrature_error) = albedo_by_quadrature(ggx, view);
                assert!(
                    quadrature_error < 1e-6,
                    "cell ({a}, {t}): reference quadrature not converged ({quadrature_error:e})"
                );
                out.push(Reference { a, t, ggx, view, albedo });
            }
        }
        out
    })
}

/// The fitter's albedo integrator (`fit::lobe_albedo` at the default 128 per axis) against an
/// independent quadrature, at the table's own cell coordinates. Its documentation claims
/// 128 per axis is within 1e-4 of the converged value everywhere; that is the bound asserted.
/// (The reference was checked against unbiased importance sampling with `sample_l`, 2e7
/// samples, at the worst cell: 0.885499 +- 4.9e-5 against the quadrature's 0.8856075.)
#[test]
fn lobe_albedo_at_128_is_within_its_documented_1e4() {
    let (mut worst, mut detail) = ((0.0f64, 0, 0), String::new());
    for &Reference { a, t, ggx: g, view: v, albedo: [norm, fresnel] } in references() {
        let fit = lobe_albedo(g, v, 128);
        let err = (fit.norm - norm).abs().max((fit.fresnel - fresnel).abs());
        if err > worst.0 {
            worst = (err, a, t);
            detail = format!(
                "alpha {:.3e}, cos {:.4}: lobe_albedo norm {:.7} fresnel {:.7}, quadrature {norm:.7} {fresnel:.7}",
                g.alpha(),
                v.z,
                fit.norm,
                fit.fresnel
            );
        }
    }
    println!("lobe_albedo(128): worst error {:.2e} at cell ({}, {}): {detail}", worst.0, worst.1, worst.2);
    let over = references()
        .iter()
        .filter(|r| {
            let fit = lobe_albedo(r.ggx, r.view, 128);
            (fit.norm - r.albedo[0]).abs().max((fit.fresnel - r.albedo[1]).abs()) > 1e-4
        })
        .count();
    assert!(
        worst.0 <= 1e-4,
        "cell ({}, {}), {detail}: error {:.2e} > 1e-4 ({over} of {} cells over)",
        worst.1,
        worst.2,
        worst.0,
        references().len()
    );
}

/// The shipped table's `norm` and `fresnel` against the same independent quadrature: within
/// the integrator's documented 1e-4 plus f32 rounding.
#[test]
fn shipped_table_albedo_matches_independent_quadrature() {
    let table = LtcTable::ggx();
    let (mut worst, mut detail) = ((0.0f64, 0, 0), String::new());
    for &Reference { a, t, ggx: g, view: v, albedo: [norm, fresnel] } in references() {
        let e = table.cell(a, t);
        let err = (f64::from(e.norm) - norm).abs().max((f64::from(e.fresnel) - fresnel).abs());
        if err > worst.0 {
            worst = (err, a, t);
            detail = format!(
                "alpha {:.3e}, cos {:.4}: table norm {} fresnel {}, quadrature {norm:.7} {fresnel:.7}",
                g.alpha(),
                v.z,
                e.norm,
                e.fresnel
            );
        }
    }
    println!("shipped table albedo: worst error {:.2e} at cell ({}, {}): {detail}", worst.0, worst.1, worst.2);
    assert!(worst.0 <= 1e-4 + 1e-7, "cell ({}, {}), {detail}: error {:.2e} > 1e-4", worst.1, worst.2, worst.0);
}

/// Resampling at the table's own size returns its cells (to f32 rounding of the texel
/// coordinate) except in the last row, fitted at `COS_THETA_MIN` rather than at its nominal
/// grazing view; another size keeps the BRDF; sizes out of range are refused.
#[test]
fn resampling_keeps_the_cells_and_the_brdf() {
    let shipped = LtcTable::ggx();
    let (size, same) = (shipped.size(), shipped.resampled(shipped.size()).unwrap());
    for (a, b) in shipped.cells().zip(same.cells()).take(size * (size - 1)) {
        let channels = |e: TableEntry| [e.m_inv[0], e.m_inv[1], e.m_inv[2], e.m_inv[3], e.norm, e.fresnel];
        let (a, b) = (channels(a), channels(b));
        for k in 0..a.len() {
            assert!((a[k] - b[k]).abs() <= 1e-5 * a[k].abs().max(1.0), "{a:?} vs {b:?}");
        }
    }
    let small = shipped.resampled(16).unwrap();
    assert_eq!((small.size(), small.brdf()), (16, shipped.brdf()));
    assert!(small.provenance().ends_with("resampled at 16x16"), "{}", small.provenance());
    assert!(shipped.resampled(1).is_err() && shipped.resampled(100_000).is_err());
}

/// A file whose checksum is valid but whose cells no fit produces (a negative norm, a Fresnel
/// term below 0 or above the norm) is refused, naming the cell; a norm above 1 is not refused
/// (other BRDFs' lobes reach it).
#[test]
fn impossible_cells_with_a_valid_checksum_are_refused() {
    let table = random_table(8, 5);
    let bytes = table.to_bytes();
    let cells_at = HEADER_LEN + table.provenance().len();
    for (cell, channel, value, needle) in
        [(3, 4, -1.0f32, "norm -1 is negative"), (10, 5, -5.0, "Fresnel term -5"), (20, 5, 1.5, "Fresnel term 1.5")]
    {
        let mut b = bytes.clone();
        let at = cells_at + (cell * CHANNELS + channel) * 4;
        b[at..at + 4].copy_from_slice(&value.to_le_bytes());
        fix_crc(&mut b);
        let e = LtcTable::from_bytes(&b).expect_err(needle);
        assert!(matches!(e, TableError::Implausible { cell: c, .. } if c == cell), "{e:?}");
        assert!(e.to_string().contains(needle) && e.to_string().contains(&format!("cell {cell}")), "{e}");
    }
    let mut b = bytes.clone();
    let at = cells_at + (7 * CHANNELS + 4) * 4;
    b[at..at + 4].copy_from_slice(&6.0f32.to_le_bytes());
    fix_crc(&mut b);
    assert!(LtcTable::from_bytes(&b).is_ok(), "norm 6 with its Fresnel term below it");
    // The shipped table passes the same check.
    assert!(LtcTable::from_bytes(&LtcTable::ggx().to_bytes()).is_ok());
}
