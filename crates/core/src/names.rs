//! Name enums, each written once: [`named!`] defines an enum from one list of variants with
//! the names the case files and CSV files spell them with, and derives everything else from
//! that list: `ALL` (in order), `name`, `parse`, `accepted` (for "accepted: …" messages),
//! `Display`, and the [`Named`] trait. A variant cannot be added without its name, nor be
//! left out of `ALL`, and a `match` over the enum lists every variant (no `_ =>`).

/// A name enum: one list, its case-file spellings, a parser and the "accepted:" text.
pub trait Named: Copy + PartialEq + 'static {
    /// Every variant, in the order of the list.
    const ALL: &'static [Self];
    /// Its name, as the case files and CSV files write it.
    fn name(self) -> &'static str;
    /// The variant of a name.
    fn parse(s: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|x| x.name() == s)
    }
    /// Every name, comma-separated.
    fn accepted() -> String {
        Self::ALL.iter().map(|x| x.name()).collect::<Vec<_>>().join(", ")
    }
}

pub use crate::named;

/// The number of names in a list (the length of a [`named!`] enum's `ALL`).
pub const fn count(names: &[&str]) -> usize {
    names.len()
}

/// Define a name enum: `named! { /// doc  pub enum E { /// doc  A => "a", B => "b", } }`.
/// Derives `Debug, Clone, Copy, PartialEq, Eq, Hash`; more derives go in the attributes.
#[macro_export]
macro_rules! named {
    ($(#[$meta:meta])* $vis:vis enum $name:ident { $($(#[$vmeta:meta])* $variant:ident => $text:literal,)+ }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        $vis enum $name {
            $($(#[$vmeta])* $variant,)+
        }

        impl $name {
            /// Every variant, in the order of the list.
            pub const ALL: [$name; $crate::names::count(&[$(stringify!($variant)),+])] = [$($name::$variant),+];

            /// Its name, as the case files and CSV files write it.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)+
                }
            }

            /// The variant of a name.
            pub fn parse(s: &str) -> ::core::option::Option<$name> {
                match s {
                    $($text => ::core::option::Option::Some($name::$variant),)+
                    _ => ::core::option::Option::None,
                }
            }

            /// Every name, comma-separated (for "accepted: …").
            pub fn accepted() -> String {
                $name::ALL.map($name::name).join(", ")
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl $crate::names::Named for $name {
            const ALL: &'static [$name] = &$name::ALL;
            fn name(self) -> &'static str {
                $name::name(self)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::Named;

    crate::named! {
        /// A test list.
        enum Fruit {
            /// The first.
            Apple => "apple",
            Pear => "pear-tree",
        }
    }

    #[test]
    fn one_list_gives_all_names_and_parsing() {
        assert_eq!(Fruit::ALL, [Fruit::Apple, Fruit::Pear]);
        assert_eq!(Fruit::Pear.name(), "pear-tree");
        assert_eq!(Fruit::parse("apple"), Some(Fruit::Apple));
        assert_eq!(Fruit::parse("Apple"), None);
        assert_eq!(Fruit::accepted(), "apple, pear-tree");
        assert_eq!(<Fruit as Named>::ALL.len(), 2);
        assert_eq!(<Fruit as Named>::parse("pear-tree"), Some(Fruit::Pear));
        assert_eq!(Fruit::Pear.to_string(), "pear-tree");
    }
}
