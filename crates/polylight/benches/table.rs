//! Table lookups per second: `LtcTable::ggx().lookup` over a grid of (roughness, cos theta).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use polylight::LtcTable;
use std::hint::black_box;
use std::time::Duration;

/// Grid points per axis; `GRID^2` lookups per iteration.
const GRID: usize = 32;

fn bench_lookup(c: &mut Criterion) {
    let table = LtcTable::ggx();
    // Off the texel centres, so every lookup blends four cells.
    let queries: Vec<(f32, f32)> = (0..GRID * GRID)
        .map(|k| {
            let (i, j) = (k % GRID, k / GRID);
            let roughness = (i as f32 + 0.37) / GRID as f32;
            let cos_theta = (j as f32 + 0.61) / GRID as f32;
            (roughness, cos_theta)
        })
        .collect();
    let mut group = c.benchmark_group("table");
    group
        .throughput(Throughput::Elements(queries.len() as u64))
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    group.bench_function("lookup_ggx_64", |b| {
        b.iter(|| {
            let queries = black_box(&queries);
            let mut sum = 0.0f32;
            for &(roughness, cos_theta) in queries {
                let e = table.lookup(roughness, cos_theta);
                sum += e.m_inv[0] + e.m_inv[1] + e.m_inv[2] + e.m_inv[3] + e.norm + e.fresnel;
            }
            black_box(sum)
        });
    });
    group.finish();
}

criterion_group!(benches, bench_lookup);
criterion_main!(benches);
