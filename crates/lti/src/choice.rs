//! Named choices: one enum per concept, one name per variant, used everywhere.
//!
//! [`choice!`](crate::choice!) defines a fieldless enum whose variants each carry one stable
//! `snake_case` name (and optional aliases accepted on input). From that single table it derives
//! `ALL`, `NAMES`, `name()`, `parse()`, `Display`, `FromStr` (whose error, [`UnknownChoice`],
//! lists the valid names), serde `Serialize`/`Deserialize` by name, and, with this crate's
//! `clap` feature, `clap::ValueEnum` (so every command-line flag of that type lists its values
//! in `--help`). Scenario files, JSON and the command line therefore spell a choice the same way.

/// A name that is not one of a choice's names.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown {what} `{found}` (valid: {})", valid.join(", "))]
pub struct UnknownChoice {
    /// What was being chosen (`"model"`, `"frame"`, …).
    pub what: &'static str,
    /// The name given.
    pub found: String,
    /// The valid names.
    pub valid: &'static [&'static str],
}

#[doc(hidden)]
pub mod __private {
    #[cfg(feature = "clap")]
    pub use clap;
    pub use serde;
}

/// Defines a named choice (module docs). Syntax:
/// ```
/// lti::choice! {
///     /// How a fruit is served.
///     pub enum Serving("serving") {
///         /// Whole.
///         Whole = "whole",
///         /// In slices (also accepted: `sliced`).
///         Slices = "slices" | "sliced",
///     }
/// }
/// assert_eq!(Serving::parse("sliced"), Some(Serving::Slices));
/// assert_eq!(Serving::Slices.name(), "slices");
/// assert_eq!("pie".parse::<Serving>().unwrap_err().to_string(),
///            "unknown serving `pie` (valid: whole, slices)");
/// ```
#[macro_export]
macro_rules! choice {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident($what:literal) {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal $(| $alias:literal)* ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; $crate::__choice_count!($($variant)+)] = [$($name::$variant),+];
            /// The stable names, in the order of [`Self::ALL`].
            pub const NAMES: [&'static str; $crate::__choice_count!($($variant)+)] = [$($text),+];

            /// The stable name (scenario files, JSON, the command line).
            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }

            /// The variant of a name or alias; `None` if unknown.
            pub fn parse(s: &str) -> Option<Self> {
                match s {
                    $($text $(| $alias)* => Some($name::$variant),)+
                    _ => None,
                }
            }
        }

        impl ::core::fmt::Display for $name {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::core::str::FromStr for $name {
            type Err = $crate::choice::UnknownChoice;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::parse(s).ok_or_else(|| $crate::choice::UnknownChoice {
                    what: $what,
                    found: s.to_string(),
                    valid: &Self::NAMES,
                })
            }
        }

        impl $crate::choice::__private::serde::Serialize for $name {
            fn serialize<S>(&self, serializer: S) -> Result<S::Ok, S::Error>
            where
                S: $crate::choice::__private::serde::Serializer,
            {
                serializer.serialize_str(self.name())
            }
        }

        impl<'de> $crate::choice::__private::serde::Deserialize<'de> for $name {
            fn deserialize<D>(deserializer: D) -> Result<Self, D::Error>
            where
                D: $crate::choice::__private::serde::Deserializer<'de>,
            {
                let s = <::std::string::String as $crate::choice::__private::serde::Deserialize>::deserialize(deserializer)?;
                s.parse().map_err(<D::Error as $crate::choice::__private::serde::de::Error>::custom)
            }
        }

        $crate::__choice_value_enum!($name { $($variant = $text $(| $alias)*),+ });
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __choice_count {
    () => { 0usize };
    ($head:tt $($tail:tt)*) => { 1usize + $crate::__choice_count!($($tail)*) };
}

#[cfg(feature = "clap")]
#[doc(hidden)]
#[macro_export]
macro_rules! __choice_value_enum {
    ($name:ident { $($variant:ident = $text:literal $(| $alias:literal)*),+ }) => {
        impl $crate::choice::__private::clap::ValueEnum for $name {
            fn value_variants<'a>() -> &'a [Self] {
                &Self::ALL
            }
            fn to_possible_value(&self) -> Option<$crate::choice::__private::clap::builder::PossibleValue> {
                Some(match self {
                    $($name::$variant => $crate::choice::__private::clap::builder::PossibleValue::new($text)
                        $(.alias($alias))*),+
                })
            }
            fn from_str(input: &str, _ignore_case: bool) -> Result<Self, String> {
                input.parse::<Self>().map_err(|e| e.to_string())
            }
        }
    };
}

#[cfg(not(feature = "clap"))]
#[doc(hidden)]
#[macro_export]
macro_rules! __choice_value_enum {
    ($($t:tt)*) => {};
}

#[cfg(test)]
mod tests {
    crate::choice! {
        /// A test choice.
        enum Colour("colour") {
            /// Red.
            Red = "red",
            /// Dark blue (alias `navy`).
            DarkBlue = "dark_blue" | "navy",
        }
    }

    #[test]
    fn names_parse_aliases_and_serde_agree() {
        assert_eq!(Colour::NAMES, ["red", "dark_blue"]);
        assert_eq!(Colour::parse("navy"), Some(Colour::DarkBlue));
        assert_eq!(Colour::parse("blue"), None);
        for c in &Colour::ALL {
            let json = serde_json::to_string(c).expect("serialises");
            assert_eq!(json, format!("\"{}\"", c.name()));
            let back: Colour = serde_json::from_str(&json).expect("deserialises");
            assert_eq!(back, *c);
        }
        let err = serde_json::from_str::<Colour>("\"green\"").unwrap_err();
        assert!(
            err.to_string()
                .contains("unknown colour `green` (valid: red, dark_blue)")
        );
    }
}
