//! Kingery & Bulmash 1984 (ARBRL-TR-02555) metric coefficients, as tabulated in UFC 3-340-02.
//!
//! Where independent copies of the tables disagree, the value here is the one most copies give
//! (the one open case, a surface-burst impulse coefficient, is discussed in the parent module).
//! Form:
//! `U = K0 + K1·log10(Z)`, `log10(Y) = Σ C_i·U^i`, Z in m/kg^(1/3).
//!
//! Units of Y: pressures kPa; impulses kPa·ms/kg^(1/3); times ms/kg^(1/3); shock velocity m/ms.

use super::{Fit, Segment};

/// The most coefficients of any fit (the surface-burst shock velocity, C_0..C_14).
pub(crate) const MAX_TERMS: usize = 15;

/// `c` padded with zeros to [`MAX_TERMS`] (at compile time, for the coefficient tables). Here,
/// with the tables, so that the build script, which includes this file, shares it.
pub(crate) const fn pad(c: &[f64]) -> [f64; MAX_TERMS] {
    let mut out = [0.0; MAX_TERMS];
    let mut i = 0;
    while i < c.len() {
        out[i] = c[i];
        i += 1;
    }
    out
}

/// Free-air burst, incident pressure, kPa.
pub(super) const FREE_AIR_SIDE_ON_OVERPRESSURE: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0531,
        z_max: 40.0,
        k0: -0.214362789151,
        k1: 1.35034249993,
        c: pad(&[
            2.611368669,
            -1.69012801396,
            0.00804973591951,
            0.336743114941,
            -0.00516226351334,
            -0.0809228619888,
            -0.00478507266747,
            0.00793030472242,
            0.0007684469735,
        ]),
    }],
};

/// Free-air burst, reflected pressure, kPa.
pub(super) const FREE_AIR_REFLECTED_OVERPRESSURE: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0531,
        z_max: 40.0,
        k0: -0.214362789151,
        k1: 1.35034249993,
        c: pad(&[
            3.22958031387,
            -2.21400538997,
            0.035119031446,
            0.657599992109,
            0.0141818951887,
            -0.243076636231,
            -0.0158699803158,
            0.0492741184234,
            0.00227639644004,
            -0.00397126276058,
        ]),
    }],
};

/// Free-air burst, incident impulse, kPa·ms/kg^(1/3).
pub(super) const FREE_AIR_SIDE_ON_IMPULSE: Fit = Fit {
    segments: &[
        Segment {
            z_min: 0.0531,
            z_max: 0.792,
            k0: 2.34723921354,
            k1: 3.24299066475,
            c: pad(&[
                2.38830516757,
                -0.443749377691,
                0.168825414684,
                0.0348138030308,
                -0.010435192824,
            ]),
        },
        Segment {
            z_min: 0.792,
            z_max: 40.0,
            k0: -1.75305660315,
            k1: 2.30629231803,
            c: pad(&[
                1.55197227115,
                -0.40463292088,
                -0.0142721946082,
                0.00912366316617,
                -0.0006750681404,
                -0.00800863718901,
                0.00314819515931,
                0.00152044783382,
                -0.0007470265899,
            ]),
        },
    ],
};

/// Free-air burst, reflected impulse, kPa·ms/kg^(1/3).
pub(super) const FREE_AIR_REFLECTED_IMPULSE: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0531,
        z_max: 40.0,
        k0: -0.204004553231,
        k1: 1.37882996018,
        c: pad(&[
            2.55875660396,
            -0.903118886091,
            0.101771877942,
            -0.0242139751146,
        ]),
    }],
};

/// Free-air burst, arrival time, ms/kg^(1/3).
pub(super) const FREE_AIR_ARRIVAL_TIME: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0531,
        z_max: 40.0,
        k0: -0.253273111999,
        k1: 1.37407043777,
        c: pad(&[
            0.0720707787637,
            1.36456871214,
            -0.0570035692784,
            -0.182832224796,
            0.0118851436014,
            0.0432648687627,
            -0.0007997367834,
            -0.00436073555033,
        ]),
    }],
};

/// Free-air burst, positive duration, ms/kg^(1/3).
pub(super) const FREE_AIR_POSITIVE_DURATION: Fit = Fit {
    segments: &[
        Segment {
            z_min: 0.147,
            z_max: 0.888,
            k0: 2.26367268496,
            k1: 5.11588554305,
            c: pad(&[
                -0.686608550419,
                0.164953518069,
                0.127788499497,
                0.00291430135946,
                0.00187957449227,
                0.0173413962543,
                0.00269739758043,
                -0.00361976502798,
                -0.00100926577934,
            ]),
        },
        Segment {
            z_min: 0.888,
            z_max: 2.28,
            k0: -1.33361206714,
            k1: 9.2996288611,
            c: pad(&[
                0.23031841078,
                -0.0297944268969,
                0.0306329542941,
                0.018340557407,
                -0.0173964666286,
                -0.00106321963576,
                0.0056206003128,
                0.0001618217499,
                -0.0006860188944,
            ]),
        },
        Segment {
            z_min: 2.28,
            z_max: 40.0,
            k0: -3.13005805346,
            k1: 3.1524725364,
            c: pad(&[
                0.621036276475,
                0.0967031995552,
                -0.00801302059667,
                0.00482705779732,
                0.00187587272287,
                -0.00246738509321,
                -0.000841116668,
                0.0006193291052,
            ]),
        },
    ],
};

/// Free-air burst, shock velocity, m/ms.
pub(super) const FREE_AIR_SHOCK_VELOCITY: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0531,
        z_max: 40.0,
        k0: -0.214362789151,
        k1: 1.35034249993,
        c: pad(&[
            -0.144615443471,
            -0.650507560471,
            0.291320654009,
            0.307916322787,
            -0.183361123489,
            -0.197740454538,
            0.0909119559768,
            0.0898926178054,
            -0.0287370990248,
            -0.0248730221702,
            0.00496311705671,
            0.00372242076361,
            -0.0003533736952,
            -0.0002292913709,
        ]),
    }],
};

/// Surface burst, incident pressure, kPa.
pub(super) const SURFACE_SIDE_ON_OVERPRESSURE: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0674,
        z_max: 40.0,
        k0: -0.214362789151,
        k1: 1.35034249993,
        c: pad(&[
            2.78076916577,
            -1.6958988741,
            -0.154159376846,
            0.514060730593,
            0.0988534365274,
            -0.293912623038,
            -0.0268112345019,
            0.109097496421,
            0.00162846756311,
            -0.0214631030242,
            0.0001456723382,
            0.00167847752266,
        ]),
    }],
};

/// Surface burst, reflected pressure, kPa.
pub(super) const SURFACE_REFLECTED_OVERPRESSURE: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0674,
        z_max: 40.0,
        k0: -0.240657322658,
        k1: 1.36637719229,
        c: pad(&[
            3.40283217581,
            -2.21030870597,
            -0.218536586295,
            0.895319589372,
            0.24989009775,
            -0.569249436807,
            -0.11791682383,
            0.224131161411,
            0.0245620259375,
            -0.0455116002694,
            -0.00190930738887,
            0.00361471193389,
        ]),
    }],
};

/// Surface burst, incident impulse, kPa·ms/kg^(1/3).
pub(super) const SURFACE_SIDE_ON_IMPULSE: Fit = Fit {
    segments: &[
        Segment {
            z_min: 0.0674,
            z_max: 0.955,
            k0: 2.06761908721,
            k1: 3.0760329666,
            c: pad(&[
                2.52455620925,
                -0.502992763686,
                0.171335645235,
                0.0450176963051,
                -0.0118964626402,
            ]),
        },
        Segment {
            z_min: 0.955,
            z_max: 40.0,
            k0: -1.94708846747,
            k1: 2.40697745406,
            c: pad(&[
                1.67281645863,
                -0.384519026965,
                -0.0260816706301,
                0.00595798753822,
                0.014544526107,
                -0.00663289334734,
                -0.00284189327204,
                0.0013644816227,
            ]),
        },
    ],
};

/// Surface burst, reflected impulse, kPa·ms/kg^(1/3).
pub(super) const SURFACE_REFLECTED_IMPULSE: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0674,
        z_max: 40.0,
        k0: -0.246208804814,
        k1: 1.33422049854,
        c: pad(&[
            2.70588058103,
            -0.949516092853,
            0.112136118689,
            -0.0250659183287,
        ]),
    }],
};

/// Surface burst, arrival time, ms/kg^(1/3).
pub(super) const SURFACE_ARRIVAL_TIME: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0674,
        z_max: 40.0,
        k0: -0.202425716178,
        k1: 1.37784223635,
        c: pad(&[
            -0.0591634288046,
            1.35706496258,
            0.052492798645,
            -0.196563954086,
            -0.0601770052288,
            0.0696360270891,
            0.0215297490092,
            -0.0161658930785,
            -0.00232531970294,
            0.00147752067524,
        ]),
    }],
};

/// Surface burst, positive duration, ms/kg^(1/3).
pub(super) const SURFACE_POSITIVE_DURATION: Fit = Fit {
    segments: &[
        Segment {
            z_min: 0.178,
            z_max: 1.01,
            k0: 1.92946154068,
            k1: 5.25099193925,
            c: pad(&[
                -0.614227603559,
                0.130143717675,
                0.134872511954,
                0.0391574276906,
                -0.00475933664702,
                -0.00428144598008,
            ]),
        },
        Segment {
            z_min: 1.01,
            z_max: 2.78,
            k0: -2.12492525216,
            k1: 9.2996288611,
            c: pad(&[
                0.315409245784,
                -0.0297944268976,
                0.030632954288,
                0.0183405574086,
                -0.0173964666211,
                -0.00106321963633,
                0.00562060030977,
                0.0001618217499,
                -0.0006860188944,
            ]),
        },
        Segment {
            z_min: 2.78,
            z_max: 40.0,
            k0: -3.53626218091,
            k1: 3.46349745571,
            c: pad(&[
                0.686906642409,
                0.0933035304009,
                -0.0005849420883,
                -0.00226884995013,
                -0.00295908591505,
                0.00148029868929,
            ]),
        },
    ],
};

/// Surface burst, shock velocity, m/ms.
pub(super) const SURFACE_SHOCK_VELOCITY: Fit = Fit {
    segments: &[Segment {
        z_min: 0.0674,
        z_max: 40.0,
        k0: -0.202425716178,
        k1: 1.37784223635,
        c: pad(&[
            -0.06621072854,
            -0.698029762594,
            0.158916781906,
            0.443812098136,
            -0.113402023921,
            -0.369887075049,
            0.129230567449,
            0.19857981197,
            -0.0867636217397,
            -0.0620391900135,
            0.0307482926566,
            0.0102657234407,
            -0.00546533250772,
            -0.000693180974,
            0.0003847494916,
        ]),
    }],
};
