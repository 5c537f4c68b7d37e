//! The engine's known-answer and stability tests: each module checks one
//! mechanical feature against beam theory, free fall, restitution, energy
//! balance or another closed form, or a hard case that must stay finite. One
//! test binary rather than one per file: each would link the engine again.

mod common;
mod loose;

mod bar_buckling;
mod bundled_scenes;
mod cantilever;
mod contact;
mod contact_interval;
mod critical_step;
mod damping;
mod energy_stability;
mod floor_mass;
mod free_fall;
mod fuzz_inputs;
mod hard_cases;
mod initial_conditions;
mod lattice_strength;
mod live;
mod load_stages;
mod mass_scaling;
mod model_size;
mod portal;
mod pushover;
mod results;
mod resume;
mod rocking;
mod sleep;
mod stability_suite;
mod stages;
mod time_settings;
