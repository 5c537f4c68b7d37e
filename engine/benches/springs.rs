//! Spring updates per second for frames of 3, 10 and 20 storeys (issue: engine
//! core performance). `cargo bench -p engine --bench springs`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

use engine::model::Model;
use engine::pipeline::Simulation;

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group.sample_size(10);
    for storeys in [3usize, 10, 20] {
        let text = engine::bench::frame_scene(storeys, 3);
        let scene = engine::scene::parse(&text, "bench").unwrap();
        let model = Model::from_scene(&scene);
        let springs = model.spring_count() as u64;
        let mut sim = Simulation::new(&scene, model).unwrap();
        group.throughput(Throughput::Elements(springs));
        group.bench_function(format!("{storeys}-storey 3x3 frame"), |b| {
            b.iter(|| sim.step().unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
