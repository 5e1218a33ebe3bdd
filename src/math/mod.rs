//! Numerical building blocks that know no physics: quadrature rules, root
//! finders and small matrices ([`numerics`]), polynomial roots ([`poly`]),
//! adaptive Gauss-Kronrod integration ([`quad`]), 1/3-octave bands ([`bands`]),
//! the runtime choice of the instruction set for hot loops ([`simd`]).

pub mod bands;
pub mod numerics;
pub mod poly;
pub mod quad;
pub mod simd;
pub mod trig;
