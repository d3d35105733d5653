//! Tri: a comparison's truth over an interval.

/// A comparison's truth over an interval: definitely true, definitely false, or either.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tri {
    False,
    True,
    Both,
}

impl Tri {
    pub fn from_bool(b: bool) -> Tri {
        if b {
            Tri::True
        } else {
            Tri::False
        }
    }
    pub fn negate(self) -> Tri {
        match self {
            Tri::False => Tri::True,
            Tri::True => Tri::False,
            Tri::Both => Tri::Both,
        }
    }
    pub fn and(self, o: Tri) -> Tri {
        match (self, o) {
            (Tri::False, _) | (_, Tri::False) => Tri::False,
            (Tri::True, Tri::True) => Tri::True,
            _ => Tri::Both,
        }
    }
    pub fn or(self, o: Tri) -> Tri {
        self.negate().and(o.negate()).negate()
    }
    pub fn xor(self, o: Tri) -> Tri {
        match (self, o) {
            (Tri::Both, _) | (_, Tri::Both) => Tri::Both,
            (a, b) => Tri::from_bool(a != b),
        }
    }
    /// Whether the comparison may be true.
    pub fn may(self) -> bool {
        self != Tri::False
    }
    /// `True` where `t` holds, `False` where `f` does, `Both` where neither (never both), with no
    /// branch.
    #[inline(always)]
    pub fn of(t: bool, f: bool) -> Tri {
        match (t as u8) | ((f as u8) << 1) {
            1 => Tri::True,
            2 => Tri::False,
            _ => Tri::Both,
        }
    }
}
