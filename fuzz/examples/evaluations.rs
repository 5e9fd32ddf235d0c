//! N bound evaluations on one thread, for instruction counting (`valgrind --tool=callgrind`):
//! `evaluations N full` (every claim with its steps, the chain shared; the default) or
//! `evaluations N headline` (every claim's lhs and rhs only).
use fuzz::claims::{Chain, Constants, Headline, Value};
use fuzz::point::Point;
use fuzz::sampler::{Domain, Mode, sample};
use fuzz::{CLAIMS, Setup};
use rand::SeedableRng;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let headline = args.next().is_some_and(|m| m == "headline");
    let setup = Setup::thesis().expect("thesis setup");
    let k = Constants::new(&setup);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut acc = 0.0;
    let mut buf = Value::from_headline(Headline {
        lhs: 0.0,
        rhs: 0.0,
        relation: fuzz::Relation::Le,
    });
    for _ in 0..n {
        let x = sample(&setup, Domain::Region, Mode::Uniform, &mut rng);
        let p = Point::new(&setup, &x);
        let region = CLAIMS.iter().filter(|c| c.domain == Domain::Region);
        acc += if headline {
            region
                .map(|c| c.headline(&k, &p, false).ratio())
                .sum::<f64>()
        } else {
            let chain = Chain::new(&k, &p);
            region
                .map(|c| {
                    c.evaluate_into(&k, &p, &chain, false, &mut buf);
                    std::hint::black_box(&buf).ratio()
                })
                .sum::<f64>()
        };
    }
    println!("{acc}");
}
