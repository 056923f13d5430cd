//! Sobol' direction numbers: the first 12 dimensions of S. Joe and F. Y. Kuo's
//! `new-joe-kuo-6.21201` (<https://web.maths.unsw.edu.au/~fkuo/sobol/>), from
//! S. Joe and F. Y. Kuo, "Constructing Sobol sequences with better
//! two-dimensional projections", SIAM J. Sci. Comput. 30, 2635–2654 (2008).
//!
//! Dimension 1 is not in the file: it is the van der Corput sequence (every
//! m_k = 1, the identity generator matrix). Rows 2–12 are copied from the file
//! (its columns d, s, a, m_i), cross-checked against the table SciPy ships
//! (`scipy/stats/_sobol_direction_numbers.npz`, `poly` = x^s + … + 1 with the
//! inner coefficients `a`, `vinit` = the m_i). The data is distributed under
//! the licence below, also in `www/vendor/joe-kuo/LICENSE`:
//!
//! ```text
//! Copyright (c) 2008, Frances Y. Kuo and Stephen Joe
//! All rights reserved.
//!
//! Redistribution and use in source and binary forms, with or without
//! modification, are permitted provided that the following conditions are met:
//!
//!     * Redistributions of source code must retain the above copyright
//!       notice, this list of conditions and the following disclaimer.
//!
//!     * Redistributions in binary form must reproduce the above copyright
//!       notice, this list of conditions and the following disclaimer in the
//!       documentation and/or other materials provided with the distribution.
//!
//!     * Neither the names of the copyright holders nor the names of the
//!       University of New South Wales and the University of Waikato
//!       and its contributors may be used to endorse or promote products derived
//!       from this software without specific prior written permission.
//!
//! THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS ``AS IS'' AND ANY
//! EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT LIMITED TO, THE IMPLIED
//! WARRANTIES OF MERCHANTABILITY AND FITNESS FOR A PARTICULAR PURPOSE ARE
//! DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT HOLDERS BE LIABLE FOR ANY
//! DIRECT, INDIRECT, INCIDENTAL, SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES
//! (INCLUDING, BUT NOT LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES;
//! LOSS OF USE, DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND
//! ON ANY THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT
//! (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE OF THIS
//! SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.
//! ```

/// One dimension's primitive polynomial and initial direction numbers.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Primitive {
    /// Degree s of the primitive polynomial x^s + a_1 x^{s−1} + … + a_{s−1} x + 1.
    pub s: u32,
    /// The inner coefficients a_1 … a_{s−1} as bits, a_1 the most significant.
    pub a: u32,
    /// The initial direction numbers m_1 … m_s (m_k odd, m_k < 2^k); unused entries 0.
    pub m: [u32; 5],
}

/// Dimensions 2–12 of `new-joe-kuo-6.21201` (the file's d = 2 … 12), in order.
pub(crate) const DIMENSIONS_2_TO_12: [Primitive; 11] = [
    Primitive { s: 1, a: 0, m: [1, 0, 0, 0, 0] },
    Primitive { s: 2, a: 1, m: [1, 3, 0, 0, 0] },
    Primitive { s: 3, a: 1, m: [1, 3, 1, 0, 0] },
    Primitive { s: 3, a: 2, m: [1, 1, 1, 0, 0] },
    Primitive { s: 4, a: 1, m: [1, 1, 3, 3, 0] },
    Primitive { s: 4, a: 4, m: [1, 3, 5, 13, 0] },
    Primitive { s: 5, a: 2, m: [1, 1, 5, 5, 17] },
    Primitive { s: 5, a: 4, m: [1, 1, 5, 5, 5] },
    Primitive { s: 5, a: 7, m: [1, 1, 7, 11, 19] },
    Primitive { s: 5, a: 11, m: [1, 1, 5, 1, 1] },
    Primitive { s: 5, a: 13, m: [1, 1, 1, 3, 11] },
];
