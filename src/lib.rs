//! # wheelrail
//!
//! Vertical dynamic interaction between a railway wheelset and a slab track
//! caused by short-pitch rail corrugation: the model of T. Mazilu, "A study on
//! the wheelset/slab track vertical interaction" (Fiabilitate si Durabilitate,
//! Supplement 1/2014), with a linearised frequency-domain model beside the
//! non-linear time-domain solution and a validation harness that checks them
//! against each other, against closed forms and against the paper.
//!
//! ## The model (docs/model.md) and the architecture
//!
//! Physics (folders that know nothing of files, keys or the command line):
//!
//! - [`math`]: quadrature, root finders, polynomial roots, small matrices;
//! - [`wheelset`]: a free-free Timoshenko axle carrying six rigid bodies
//!   (axle boxes, wheels, brake discs); symmetric modes by an exact
//!   transfer-matrix frequency equation, checked against a Timoshenko finite
//!   element model; modal receptance `alpha_w(omega)` and Green's function;
//! - [`track`]: the [`track::Track`] interface (critical speed, dispersion,
//!   the moving-contact response plan, the rail's own short-time start) and
//!   its models; the residue machinery shared by every track rational in the
//!   wavenumber; the slab track of the paper (rail and half slab as two
//!   Euler-Bernoulli beams on Winkler layers);
//! - [`contact`]: the Hertz spring `Q = C_H delta^(3/2)` with loss of contact;
//! - [`excitation`]: the [`excitation::Excitation`] interface (roughness at
//!   the steps, shortest wavelength, period or none, spectral lines) and its
//!   kinds;
//! - [`green`]: convolution weights of the wheel and rail Green's functions
//!   for a piecewise-linear force; [`convolution`]: the exact fast blocked
//!   FFT convolution and the direct reference sum;
//! - [`time_domain`]: the run settings and their rules, the march behind the
//!   [`time_domain::ContactResponse`] interface (one scalar Newton solve per
//!   step, stopped at the steady state), the plan of a run and its summary;
//! - [`analysis`]: steady state (periodic excitations) and transient
//!   statistics; [`frequency`]: `dQ/r = 1 / (alpha_w + alpha_r + 1/k_H)`;
//! - [`wear`]: frictional-work wear on the Hertz patch and the linear
//!   growth rate of corrugation per wheel passage (docs/model.md §13);
//! - [`system`]: the assembled models of one case.
//!
//! Above the physics: [`config`] (the TOML configuration, one declaration
//! per key, and the one place that maps keys to models), [`study`]
//! (sweeps, resumable point stores), [`validation`] (the registry of
//! verification, validation and regression cases), [`report`] (tables and
//! plots) and [`output`] (atomic files). Data flows one way: config ->
//! models (plan objects) -> solvers -> results -> outputs; the physics
//! imports nothing from the layers above it (a test checks it).
//!
//! ## Units and sign conventions
//!
//! SI units everywhere (m, kg, s, N, rad/s; frequencies in Hz are named
//! `f`, angular frequencies `omega`); the unit is part of every
//! configuration key and is stated in every doc comment. The conventions of
//! docs/model.md hold throughout the crate:
//!
//! - vertical displacements are positive **downwards** (wheel `z_w`, rail
//!   `z_r`, slab), measured from the static equilibrium;
//! - the contact force `Q` is positive in compression, `Q0` is its static
//!   value, `dQ = Q - Q0`;
//! - the rail irregularity `r(x)` is the height of the running surface,
//!   positive **upwards**; `x = V t` is the position of the contact;
//!   the corrugation is `r(x) = a sin(2 pi x / lambda)`;
//! - harmonic quantities are `Re{A e^{i omega t}}`, waves `e^{i(omega t - k x)}`;
//!   receptances of passive systems then have `Im alpha <= 0` for `omega > 0`;
//! - so `z_w = -g_w * dQ`, `z_r = +g_r * dQ`, and the compression is
//!   `delta = delta_0 + z_w - z_r + r`.
//!
//! ## Example
//!
//! ```
//! use wheelrail::config::Config;
//! use wheelrail::system::System;
//!
//! let system = System::from_config(&Config::default()).unwrap();
//! // linearised contact stiffness at 70 kN with C_H = 9.41e10 N/m^1.5
//! let k_h = system.contact().linear_stiffness();
//! assert!((k_h - 1.2789e9).abs() < 1e5);
//! // track critical speed of the default slab track, m/s
//! let v_cr = wheelrail::track::Track::critical_speed(system.track());
//! assert!((v_cr - 455.87).abs() < 0.01);
//! ```

// `!(x <= tol)` is used on purpose: it is true for NaN, so a NaN fails a check.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
#![warn(missing_docs)]

pub mod analysis;
pub mod config;
pub mod contact;
pub mod convolution;
pub mod error;
pub mod excitation;
pub mod frequency;
pub mod green;
pub mod math;
pub mod output;
pub mod report;
pub mod study;
pub mod system;
pub mod time_domain;
pub mod tolerances;
pub mod track;
pub mod validation;
pub mod wear;
pub mod wheelset;

pub use error::{Error, NumericalError, ParameterError, Result};
