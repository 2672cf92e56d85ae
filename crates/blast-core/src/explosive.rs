//! TNT equivalence: the mass of TNT that gives the same blast as a mass of another explosive.
//!
//! The blast curves of [`crate::curves`] are for TNT. Another explosive of mass m is replaced by
//! m·f kilograms of TNT, where the equivalence factor f depends on what is to match: peak
//! pressure and impulse give different factors (an explosive can match TNT's pressure at a
//! smaller mass than its impulse). [`Explosive::tnt_equivalent_mass`] uses the pressure factor,
//! which is what sets the peak loads of this model;
//! [`Explosive::tnt_equivalent_mass_for_impulse`] the impulse factor.
//!
//! # Sources
//!
//! The factors are the "equivalent pressure" and "equivalent impulse" weight factors of UFC
//! 3-340-02 (*Structures to Resist the Effects of Accidental Explosions*, 2008), Table 2-1, as
//! transcribed in MSB B02-301 (Swedish Civil Contingencies Agency, 2017), Table 2.2. The table gives one value (or
//! none) per explosive for each of the two; where it gives only a pressure factor (PETN, Tetryl,
//! Tetrytol), the same value is used for impulse and the variant's docs say so. These are
//! averages over tests at moderate scaled distances and are uncertain to roughly ±10 %; for
//! critical work use [`Explosive::Custom`] with a factor measured for the case at hand.
//!
//! # Names
//!
//! [`Explosive::from_str`](core::str::FromStr::from_str) is the one parser of explosive names
//! (scene files, the CLI, the viewer): it takes each explosive's [`key`](Explosive::key) (`tnt`,
//! `c4`, `comp-b`, …), its [`name`](Explosive::name) and a few common spellings, ignoring case,
//! spaces and underscores (`C-4`, `Composition B`, `octol_75_25`), or a number: a custom
//! TNT-equivalence factor (finite, > 0).

use alloc::string::String;
use core::fmt;
use core::str::FromStr;

use crate::BlastError;

/// An explosive, for conversion to a TNT-equivalent mass.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[non_exhaustive]
pub enum Explosive {
    /// TNT itself (factor 1).
    #[default]
    Tnt,
    /// Composition A-3 (91/9 RDX/wax): pressure 1.09, impulse 1.07.
    CompositionA3,
    /// Composition B (60/40 RDX/TNT): pressure 1.11, impulse 0.98.
    CompositionB,
    /// Composition C-4 (91 % RDX): pressure 1.37, impulse 1.19.
    C4,
    /// Cyclotol (70/30 RDX/TNT): pressure 1.14, impulse 1.09.
    Cyclotol,
    /// HBX-1: pressure 1.17, impulse 1.16.
    Hbx1,
    /// HBX-3: pressure 1.14, impulse 0.97.
    Hbx3,
    /// H-6: pressure 1.38, impulse 1.15.
    H6,
    /// Minol II: pressure 1.20, impulse 1.11.
    Minol2,
    /// Octol 75/25 (HMX/TNT): pressure 1.06, impulse 1.06.
    Octol,
    /// PETN: pressure 1.27 (no impulse value in the table; 1.27 used for both).
    Petn,
    /// Pentolite (50/50 PETN/TNT): pressure 1.42, impulse 1.00.
    Pentolite,
    /// Tetryl: pressure 1.07 (no impulse value in the table; 1.07 used for both).
    Tetryl,
    /// Tetrytol (75/25 tetryl/TNT): pressure 1.06 (no impulse value in the table; 1.06 used
    /// for both).
    Tetrytol,
    /// TNETB: pressure 1.36, impulse 1.10.
    Tnetb,
    /// Tritonal (80/20 TNT/aluminium): pressure 1.07, impulse 0.96.
    Tritonal,
    /// ANFO (94/6 ammonium nitrate/fuel oil): pressure 0.82, impulse 0.82.
    Anfo,
    /// A user-supplied factor, used for both pressure and impulse (must be finite and > 0).
    Custom(f64),
}

/// Name, key, other spellings (normalised: lower case, no spaces, `-` for `_`), pressure and
/// impulse factor.
struct Entry {
    name: &'static str,
    key: &'static str,
    aliases: &'static [&'static str],
    pressure: f64,
    impulse: f64,
}

const fn entry(
    name: &'static str,
    key: &'static str,
    aliases: &'static [&'static str],
    pressure: f64,
    impulse: f64,
) -> Entry {
    Entry {
        name,
        key,
        aliases,
        pressure,
        impulse,
    }
}

impl Explosive {
    /// Every named explosive (not [`Explosive::Custom`]), in the order of the listings.
    pub const NAMED: [Self; 17] = [
        Self::Tnt,
        Self::CompositionA3,
        Self::CompositionB,
        Self::C4,
        Self::Cyclotol,
        Self::Hbx1,
        Self::Hbx3,
        Self::H6,
        Self::Minol2,
        Self::Octol,
        Self::Petn,
        Self::Pentolite,
        Self::Tetryl,
        Self::Tetrytol,
        Self::Tnetb,
        Self::Tritonal,
        Self::Anfo,
    ];

    /// The table row of a named explosive.
    fn entry(self) -> Option<&'static Entry> {
        const TNT: Entry = entry("TNT", "tnt", &[], 1.0, 1.0);
        const A3: Entry = entry(
            "Composition A-3",
            "comp-a3",
            &["comp-a-3", "composition-a-3", "composition-a3", "a-3", "a3"],
            1.09,
            1.07,
        );
        const B: Entry = entry(
            "Composition B",
            "comp-b",
            &["composition-b", "compb"],
            1.11,
            0.98,
        );
        const C4: Entry = entry(
            "C-4",
            "c4",
            &["c-4", "composition-c-4", "comp-c4"],
            1.37,
            1.19,
        );
        const CYCLOTOL: Entry = entry(
            "Cyclotol 70/30",
            "cyclotol",
            &["cyclotol-70/30"],
            1.14,
            1.09,
        );
        const HBX1: Entry = entry("HBX-1", "hbx-1", &["hbx1"], 1.17, 1.16);
        const HBX3: Entry = entry("HBX-3", "hbx-3", &["hbx3"], 1.14, 0.97);
        const H6: Entry = entry("H-6", "h6", &["h-6"], 1.38, 1.15);
        const MINOL: Entry = entry(
            "Minol II",
            "minol-ii",
            &["minol-2", "minol2", "minolii"],
            1.20,
            1.11,
        );
        const OCTOL: Entry = entry(
            "Octol 75/25",
            "octol",
            &["octol-75/25", "octol-75-25"],
            1.06,
            1.06,
        );
        const PETN: Entry = entry("PETN", "petn", &[], 1.27, 1.27);
        const PENTOLITE: Entry = entry(
            "Pentolite 50/50",
            "pentolite",
            &["pentolite-50/50", "pentolite-50-50"],
            1.42,
            1.00,
        );
        const TETRYL: Entry = entry("Tetryl", "tetryl", &[], 1.07, 1.07);
        const TETRYTOL: Entry = entry("Tetrytol", "tetrytol", &[], 1.06, 1.06);
        const TNETB: Entry = entry("TNETB", "tnetb", &[], 1.36, 1.10);
        const TRITONAL: Entry = entry("Tritonal", "tritonal", &[], 1.07, 0.96);
        const ANFO: Entry = entry("ANFO", "anfo", &["anfo-94/6"], 0.82, 0.82);
        Some(match self {
            Self::Tnt => &TNT,
            Self::CompositionA3 => &A3,
            Self::CompositionB => &B,
            Self::C4 => &C4,
            Self::Cyclotol => &CYCLOTOL,
            Self::Hbx1 => &HBX1,
            Self::Hbx3 => &HBX3,
            Self::H6 => &H6,
            Self::Minol2 => &MINOL,
            Self::Octol => &OCTOL,
            Self::Petn => &PETN,
            Self::Pentolite => &PENTOLITE,
            Self::Tetryl => &TETRYL,
            Self::Tetrytol => &TETRYTOL,
            Self::Tnetb => &TNETB,
            Self::Tritonal => &TRITONAL,
            Self::Anfo => &ANFO,
            Self::Custom(_) => return None,
        })
    }

    /// The explosive's common name (`"C-4"`, `"Composition B"`; `"custom"` for a factor).
    pub fn name(self) -> &'static str {
        self.entry().map_or("custom", |e| e.name)
    }

    /// The short name scene files and the CLI use (`"c4"`, `"comp-b"`; `"custom"` for a
    /// factor). [`FromStr`] accepts it.
    pub fn key(self) -> &'static str {
        self.entry().map_or("custom", |e| e.key)
    }

    /// The pressure equivalence factor (kg TNT per kg of explosive).
    pub fn pressure_factor(self) -> f64 {
        match self {
            Self::Custom(f) => f,
            named => named.entry().map_or(1.0, |e| e.pressure),
        }
    }

    /// The impulse equivalence factor (kg TNT per kg of explosive).
    pub fn impulse_factor(self) -> f64 {
        match self {
            Self::Custom(f) => f,
            named => named.entry().map_or(1.0, |e| e.impulse),
        }
    }

    /// TNT-equivalent mass (kg) of `mass_kg` kilograms of this explosive, by the pressure factor.
    /// Pass the result to [`crate::curves::Charge::new`], which validates it.
    pub fn tnt_equivalent_mass(self, mass_kg: f64) -> f64 {
        mass_kg * self.pressure_factor()
    }

    /// TNT-equivalent mass (kg) of `mass_kg` kilograms of this explosive, by the impulse factor.
    pub fn tnt_equivalent_mass_for_impulse(self, mass_kg: f64) -> f64 {
        mass_kg * self.impulse_factor()
    }

    /// Checks a [`Explosive::Custom`] factor (finite, > 0); named explosives always pass.
    ///
    /// # Errors
    ///
    /// [`BlastError::InvalidParameter`] naming `"tnt_equivalence_factor"`.
    pub fn validate(self) -> Result<Self, BlastError> {
        crate::error::positive("tnt_equivalence_factor", self.pressure_factor())?;
        Ok(self)
    }

    /// The keys of every named explosive, comma-separated, for messages.
    pub fn known_keys() -> String {
        let mut s = String::new();
        for (i, e) in Self::NAMED.iter().enumerate() {
            if i > 0 {
                s.push_str(", ");
            }
            s.push_str(e.key());
        }
        s
    }
}

/// A name [`Explosive::from_str`](FromStr::from_str) does not know, or a factor that is not a
/// finite number > 0.
#[derive(Clone, Debug, PartialEq)]
pub struct UnknownExplosive {
    /// The text as given.
    pub name: String,
}

impl fmt::Display for UnknownExplosive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown explosive {:?} (known: {}, or a TNT-equivalence factor > 0)",
            self.name,
            Explosive::known_keys()
        )
    }
}

impl core::error::Error for UnknownExplosive {}

/// Trimmed, lower case, spaces and underscores as `-`, runs of `-` collapsed.
fn normalise(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.trim().chars() {
        let c = match c {
            ' ' | '_' | '\t' => '-',
            c => c.to_ascii_lowercase(),
        };
        if c == '-' && out.ends_with('-') {
            continue;
        }
        out.push(c);
    }
    out
}

impl FromStr for Explosive {
    type Err = UnknownExplosive;

    /// See the [module docs](self#names).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let n = normalise(s);
        for (e, entry) in Self::NAMED.iter().filter_map(|&e| Some((e, e.entry()?))) {
            if n == entry.key || n == normalise(entry.name) || entry.aliases.contains(&n.as_str()) {
                return Ok(e);
            }
        }
        match s.trim().parse::<f64>() {
            Ok(f) if f.is_finite() && f > 0.0 => Ok(Self::Custom(f)),
            _ => Err(UnknownExplosive { name: s.into() }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MSB B02-301 (2017), Table 2.2 (after UFC 3-340-02, Table 2-1): key, pressure factor,
    /// impulse factor (`None`: no value in the table).
    const TABLE: [(&str, f64, Option<f64>); 17] = [
        ("tnt", 1.00, Some(1.00)),
        ("comp-a3", 1.09, Some(1.07)),
        ("comp-b", 1.11, Some(0.98)),
        ("c4", 1.37, Some(1.19)),
        ("cyclotol", 1.14, Some(1.09)),
        ("hbx-1", 1.17, Some(1.16)),
        ("hbx-3", 1.14, Some(0.97)),
        ("h6", 1.38, Some(1.15)),
        ("minol-ii", 1.20, Some(1.11)),
        ("octol", 1.06, Some(1.06)),
        ("petn", 1.27, None),
        ("pentolite", 1.42, Some(1.00)),
        ("tetryl", 1.07, None),
        ("tetrytol", 1.06, None),
        ("tnetb", 1.36, Some(1.10)),
        ("tritonal", 1.07, Some(0.96)),
        ("anfo", 0.82, Some(0.82)),
    ];

    #[test]
    fn every_named_explosive_has_the_table_factors() {
        assert_eq!(Explosive::NAMED.len(), TABLE.len());
        for (key, pressure, impulse) in TABLE {
            let e: Explosive = key.parse().unwrap();
            assert_eq!(e.key(), key);
            assert_eq!(e.pressure_factor(), pressure, "{key} pressure");
            assert_eq!(
                e.impulse_factor(),
                impulse.unwrap_or(pressure),
                "{key} impulse"
            );
            assert!(e.validate().is_ok());
        }
        for e in Explosive::NAMED {
            assert!(
                TABLE.iter().any(|t| t.0 == e.key()),
                "{} not in the table",
                e.name()
            );
        }
    }

    #[test]
    fn every_key_name_and_spelling_parses_to_its_explosive() {
        for e in Explosive::NAMED {
            assert_eq!(e.key().parse::<Explosive>(), Ok(e), "key {}", e.key());
            assert_eq!(e.name().parse::<Explosive>(), Ok(e), "name {}", e.name());
            assert_eq!(e.key().to_uppercase().parse::<Explosive>(), Ok(e));
            let entry = e.entry().unwrap();
            for alias in entry.aliases {
                assert_eq!(alias.parse::<Explosive>(), Ok(e), "alias {alias}");
            }
        }
        // The spellings the scene format has always documented.
        for (text, e) in [
            ("C-4", Explosive::C4),
            ("composition-b", Explosive::CompositionB),
            ("Composition B", Explosive::CompositionB),
            ("h-6", Explosive::H6),
            ("Pentolite", Explosive::Pentolite),
            ("octol_75_25", Explosive::Octol),
            (" Minol II ", Explosive::Minol2),
        ] {
            assert_eq!(text.parse::<Explosive>(), Ok(e), "{text}");
        }
        // Parsing returns the first match, so a spelling shared by two explosives fails the
        // loop above for the second one.
    }

    #[test]
    fn factors_and_unknown_names() {
        assert_eq!(Explosive::Tnt.tnt_equivalent_mass(3.0), 3.0);
        assert!((Explosive::C4.tnt_equivalent_mass(1.0) - 1.37).abs() < 1e-15);
        assert!((Explosive::C4.tnt_equivalent_mass_for_impulse(1.0) - 1.19).abs() < 1e-15);
        assert_eq!(Explosive::Custom(2.5).tnt_equivalent_mass(2.0), 5.0);
        assert!(Explosive::Custom(0.0).validate().is_err());
        assert!(Explosive::Custom(f64::NAN).validate().is_err());
        assert_eq!("1.25".parse::<Explosive>(), Ok(Explosive::Custom(1.25)));
        for bad in ["semtex", "", "c5", "0", "-1", "nan", "inf"] {
            let err = bad.parse::<Explosive>().unwrap_err();
            assert_eq!(err.name, bad);
            let msg = alloc::format!("{err}");
            assert!(msg.contains("comp-a3") && msg.contains("anfo"), "{msg}");
            assert!(msg.contains(&alloc::format!("{bad:?}")), "{msg}");
        }
        // A name with a line break stays one line in the message (quoted, escaped).
        let err = "c4\nsecond line".parse::<Explosive>().unwrap_err();
        assert!(!alloc::format!("{err}").contains('\n'));
    }
}
