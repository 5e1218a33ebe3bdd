//! Numerical building blocks that know no physics: quadrature rules, root
//! finders and small matrices ([`numerics`]), polynomial roots ([`poly`]),
//! adaptive Gauss-Kronrod integration ([`quad`]), 1/3-octave bands ([`bands`]).

pub mod bands;
pub mod numerics;
pub mod poly;
pub mod quad;
pub mod trig;
