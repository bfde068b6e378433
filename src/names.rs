//! The choices the library offers as fieldless enums (the mode, the backend, the
//! estimator, ...) each have one name per variant, declared once with the variant by
//! `named_enum!`: what `name`, `FromStr` and `Display` use, and, where the features ask
//! for them, what serde writes and reads and what the command line accepts. The engine's
//! types so carry no front end's attributes.

/// A fieldless enum whose variants each have one name. Besides the enum it defines `ALL`
/// (every variant, in order), `name`, `about` (the variant's first doc line), `Display`
/// and `FromStr` by name, and, with the `serde` feature, `Serialize` and `Deserialize` as
/// that name; with the `app` feature, `clap::ValueEnum`.
macro_rules! named_enum {
    (
        $(#[doc = $doc:literal])*
        $vis:vis enum $name:ident ($kind:literal) {
            $( $(#[doc = $vdoc:literal])* $variant:ident = $text:literal, )+
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
        #[non_exhaustive]
        $vis enum $name {
            $( $(#[doc = $vdoc])* $variant, )+
        }

        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; [$(stringify!($variant)),+].len()] = [$($name::$variant),+];

            /// Its name, as the command line and the result files spell it.
            pub fn name(self) -> &'static str {
                match self {
                    $( $name::$variant => $text, )+
                }
            }

            /// What it is: the first sentence of its documentation.
            pub fn about(self) -> &'static str {
                match self {
                    $( $name::$variant => $crate::names::first_sentence(concat!($($vdoc),*)), )+
                }
            }
        }

        impl $crate::names::Named for $name {
            fn all() -> &'static [$name] {
                &$name::ALL
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::error::Error;
            fn from_str(text: &str) -> Result<$name, $crate::error::Error> {
                $name::ALL.iter().copied().find(|v| v.name() == text.trim()).ok_or_else(|| {
                    $crate::error::Error::UnknownName {
                        kind: $kind,
                        given: text.to_string(),
                        names: $name::ALL.map($name::name).join(", "),
                    }
                })
            }
        }

        #[cfg(feature = "serde")]
        impl serde::Serialize for $name {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> serde::Deserialize<'de> for $name {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<$name, D::Error> {
                let text = <std::borrow::Cow<'de, str> as serde::Deserialize>::deserialize(d)?;
                text.parse().map_err(serde::de::Error::custom)
            }
        }

        #[cfg(feature = "app")]
        impl clap::ValueEnum for $name {
            fn value_variants<'a>() -> &'a [Self] {
                &$name::ALL
            }
            fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
                Some(clap::builder::PossibleValue::new(self.name()).help(self.about()))
            }
        }
    };
}

pub(crate) use named_enum;

/// A choice declared by `named_enum!`: its variants, in order.
pub trait Named: Copy + PartialEq + std::fmt::Display + 'static {
    /// Every variant, in declaration order.
    fn all() -> &'static [Self];
}

/// A set of a choice's variants (the modes a context records, say).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Set<T>(u32, std::marker::PhantomData<fn() -> T>);

impl<T: Named> Set<T> {
    /// No variant.
    pub const EMPTY: Set<T> = Set(0, std::marker::PhantomData);

    /// Exactly `items`.
    pub fn of(items: &[T]) -> Set<T> {
        items.iter().fold(Self::EMPTY, |s, &t| s.with(t))
    }

    /// Every variant.
    pub fn all() -> Set<T> {
        Self::of(T::all())
    }

    /// This set and `item`.
    pub fn with(self, item: T) -> Set<T> {
        Set(self.0 | 1 << Self::bit(item), std::marker::PhantomData)
    }

    /// Whether `item` is in it.
    pub fn contains(self, item: T) -> bool {
        self.0 & (1 << Self::bit(item)) != 0
    }

    /// Its variants, in declaration order.
    pub fn iter(self) -> impl Iterator<Item = T> {
        T::all().iter().copied().filter(move |&t| self.contains(t))
    }

    /// How many variants it holds.
    pub fn len(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Whether it holds none.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    fn bit(item: T) -> u32 {
        T::all().iter().position(|&t| t == item).map_or(31, |i| i as u32)
    }
}

impl<T: Named> std::fmt::Debug for Set<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.iter().map(|t| t.to_string())).finish()
    }
}

impl<T: Named> std::fmt::Display for Set<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<String> = self.iter().map(|t| t.to_string()).collect();
        f.write_str(&names.join(", "))
    }
}

#[cfg(feature = "serde")]
impl<T: Named + serde::Serialize> serde::Serialize for Set<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

#[cfg(feature = "serde")]
impl<'de, T: Named + serde::Deserialize<'de>> serde::Deserialize<'de> for Set<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Set<T>, D::Error> {
        let items = <Vec<T> as serde::Deserialize>::deserialize(d)?;
        Ok(Set::of(&items))
    }
}

/// The first sentence of a doc comment's text (rustdoc's lines joined), trimmed.
pub const fn first_sentence(doc: &'static str) -> &'static str {
    let bytes = doc.as_bytes();
    let (mut start, mut end) = (0, bytes.len());
    while start < end && bytes[start] == b' ' {
        start += 1;
    }
    let mut i = start;
    while i < bytes.len() {
        // A full stop ends it where a capital (or nothing) follows: "et al. 2016" goes on.
        let next_starts = i + 2 < bytes.len() && bytes[i + 1] == b' ' && bytes[i + 2].is_ascii_uppercase();
        if bytes[i] == b'.' && (i + 1 == bytes.len() || next_starts) {
            end = i;
            break;
        }
        i += 1;
    }
    let (_, tail) = bytes.split_at(start);
    let (sentence, _) = tail.split_at(end - start);
    match std::str::from_utf8(sentence) {
        Ok(s) => s,
        Err(_) => doc,
    }
}

#[cfg(test)]
mod tests {
    named_enum! {
        /// A test enum.
        enum Colour ("colour") {
            /// The first one. More words.
            Red = "red",
            /// A second, with a dot in 1.5 of it.
            Light = "light-blue",
        }
    }

    #[test]
    fn names_round_trip_and_refusals_list_them() {
        for c in Colour::ALL {
            assert_eq!(c.name().parse::<Colour>().ok(), Some(c));
        }
        assert_eq!(Colour::Red.about(), "The first one");
        assert_eq!(Colour::Light.about(), "A second, with a dot in 1.5 of it");
        let e = "green".parse::<Colour>().err().map(|e| e.to_string());
        assert_eq!(e.as_deref(), Some("\"green\" is not a colour (red, light-blue)"));
    }
}
