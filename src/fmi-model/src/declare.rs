//! The declaration macros: [`crate::enumeration!`] (an FMI enumeration as a Rust enum)
//! and [`crate::model_variables!`] (a model's variables, one line each, with their
//! typed handles). What they generate is built from [`crate::handles`].

/// Declares FMI enumeration types as Rust enums implementing [`crate::Enumeration`]:
/// for each, its FMI name and description, then one line per item (variant, FMI name,
/// description), in FMI order. One invocation may declare several enumerations.
///
/// ```
/// fmi_model::enumeration! {
///     /// How an actuator fails.
///     pub enum FaultKind: "FaultKind", "kind of an actuator fault" {
///         None = "none", "healthy actuator";
///         Bias = "bias", "additive fault";
///     }
/// }
/// use fmi_model::Enumeration;
/// assert_eq!(FaultKind::Bias.value(), 2);
/// assert_eq!(FaultKind::from_value(1), Some(FaultKind::None));
/// ```
#[macro_export]
macro_rules! enumeration {
    ($(
        $(#[$meta:meta])*
        $vis:vis enum $Name:ident : $fmi_name:literal, $description:literal {
            $( $(#[$item_meta:meta])* $Item:ident = $item_name:literal, $item_description:expr; )*
        }
    )+) => {$(
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $Name {
            $( $(#[$item_meta])* $Item, )*
        }

        impl $crate::handles::Enumeration for $Name {
            const NAME: &'static str = $fmi_name;
            const DESCRIPTION: &'static str = $description;
            const ITEMS: &'static [(Self, &'static str, &'static str)] =
                &[ $( ($Name::$Item, $item_name, $item_description), )* ];
        }
    )+};
}

/// Declares a model's variables, one line each, in the order of the model
/// description, and generates a struct of typed handles with one field per line.
///
/// A line is `name: Kind = attributes,` for a scalar, `name[n]: Kind = attributes,`
/// for the vector `name[1]..name[n]` (FMI 3.0 makes it one array), and
/// `name[n]: Record { field: Kind = attributes, ... },` for the structured vector
/// `name[1].field, ...` (elements in index order in the description). The kind is
/// [`crate::Real`], [`crate::Integer`], [`crate::Boolean`] or an
/// [`crate::Enumeration`]; the attributes are the methods of
/// [`crate::handles::Declaration`] (`input(start)`, `parameter(start)`, `output(group)`,
/// `tunable()`, `unit(..)`, `describe(..)` where `{i}` stands for the element's
/// index, ...), whose start values have the kind's type.
///
/// The value references are assigned per store in declaration order (a vector's
/// elements consecutive; a record's fields one vector after the other). `name @ vr`
/// keeps a value reference published before (it does not move the count); a value
/// reference used twice in one store fails to compile.
///
/// The struct gets `HANDLES` (the handles, a constant) and `declarations()` (the
/// variables and the enumeration types they use, in the order of first use).
#[macro_export]
macro_rules! model_variables {
    (
        $(#[$meta:meta])*
        $vis:vis struct $Name:ident { $($body:tt)* }
    ) => {
        $crate::model_variables!(@entry
            [$(#[$meta])* $vis struct $Name] [next handles vars types]
            [] [] [] [] []
            $($body)*
        );
    };

    // A structured vector: `name[n]: Record { field: Kind = attributes, ... },`.
    (@entry $hdr:tt [$next:ident $handles:ident $vars:ident $types:ident]
        [$($fields:tt)*] [$($records:tt)*] [$($alloc:tt)*] [$($ranges:tt)*] [$($table:tt)*]
        $(#[$fmeta:meta])* $field:ident [$n:literal] : $Rec:ident {
            $( $sub:ident : $sty:ty = $head:ident ( $($a:tt)* ) $( . $m:ident ( $($ma:tt)* ) )* ),* $(,)?
        } , $($rest:tt)*
    ) => {
        $crate::model_variables!(@entry $hdr [$next $handles $vars $types]
            [$($fields)* $(#[$fmeta])* pub $field: [$Rec; $n],]
            [$($records)*
                #[doc = concat!("The handles of `", stringify!($field), "[i].*`.")]
                #[derive(Clone, Copy, Debug, PartialEq, Eq)]
                pub struct $Rec { $( pub $sub: $crate::handles::Var<$sty>, )* }
                impl $crate::handles::Vars for $Rec {
                    fn extend_into(self, out: &mut ::std::vec::Vec<$crate::AnyVar>) {
                        $( out.push(self.$sub.any()); )*
                    }
                }
            ]
            [$($alloc)* $field: {
                $(
                    let $sub: [$crate::handles::Var<$sty>; $n] = {
                        let store = <$sty as $crate::handles::Kind>::STORE as usize;
                        let first = $next[store];
                        $next[store] += $n;
                        $crate::handles::consecutive(first)
                    };
                )*
                let mut all = [$Rec { $( $sub: $sub[0], )* }; $n];
                let mut k = 1;
                while k < $n {
                    all[k] = $Rec { $( $sub: $sub[k], )* };
                    k += 1;
                }
                all
            },]
            [$($ranges)* $( (<$sty as $crate::handles::Kind>::STORE, $handles.$field[0].$sub.value_reference(), $n), )*]
            [$($table)*
                for i in 1..=$n {
                    $(
                        $vars.push(
                            $crate::handles::Declaration::<$sty>::new(
                                format!(concat!(stringify!($field), "[{}].", stringify!($sub)), i),
                                $handles.$field[i - 1].$sub,
                                Some(i),
                            )
                            .$head($($a)*) $( .$m($($ma)*) )*
                            .done(),
                        );
                    )*
                }
                $( $crate::handles::push_enumeration(&mut $types, <$sty as $crate::handles::Kind>::enumeration()); )*
            ]
            $($rest)*
        );
    };

    // A vector: `name[n] (@ vr)?: Kind = attributes,`.
    (@entry $hdr:tt [$next:ident $handles:ident $vars:ident $types:ident]
        [$($fields:tt)*] [$($records:tt)*] [$($alloc:tt)*] [$($ranges:tt)*] [$($table:tt)*]
        $(#[$fmeta:meta])* $field:ident [$n:literal] $(@ $vr:literal)? : $ty:ty =
            $head:ident ( $($a:tt)* ) $( . $m:ident ( $($ma:tt)* ) )* , $($rest:tt)*
    ) => {
        $crate::model_variables!(@entry $hdr [$next $handles $vars $types]
            [$($fields)* $(#[$fmeta])* pub $field: [$crate::handles::Var<$ty>; $n],]
            [$($records)*]
            [$($alloc)* $field: {
                let store = <$ty as $crate::handles::Kind>::STORE as usize;
                let first = $crate::model_variables!(@first [$($vr)?] $next[store]);
                $crate::model_variables!(@advance [$($vr)?] $next[store] += $n);
                $crate::handles::consecutive(first)
            },]
            [$($ranges)* (<$ty as $crate::handles::Kind>::STORE, $handles.$field[0].value_reference(), $n),]
            [$($table)*
                for i in 1..=$n {
                    $vars.push(
                        $crate::handles::Declaration::<$ty>::new(
                            format!(concat!(stringify!($field), "[{}]"), i),
                            $handles.$field[i - 1],
                            Some(i),
                        )
                        .$head($($a)*) $( .$m($($ma)*) )*
                        .done(),
                    );
                }
                $crate::handles::push_enumeration(&mut $types, <$ty as $crate::handles::Kind>::enumeration());
            ]
            $($rest)*
        );
    };

    // A scalar: `name (@ vr)?: Kind = attributes,`.
    (@entry $hdr:tt [$next:ident $handles:ident $vars:ident $types:ident]
        [$($fields:tt)*] [$($records:tt)*] [$($alloc:tt)*] [$($ranges:tt)*] [$($table:tt)*]
        $(#[$fmeta:meta])* $field:ident $(@ $vr:literal)? : $ty:ty =
            $head:ident ( $($a:tt)* ) $( . $m:ident ( $($ma:tt)* ) )* , $($rest:tt)*
    ) => {
        $crate::model_variables!(@entry $hdr [$next $handles $vars $types]
            [$($fields)* $(#[$fmeta])* pub $field: $crate::handles::Var<$ty>,]
            [$($records)*]
            [$($alloc)* $field: {
                let store = <$ty as $crate::handles::Kind>::STORE as usize;
                let first = $crate::model_variables!(@first [$($vr)?] $next[store]);
                $crate::model_variables!(@advance [$($vr)?] $next[store] += 1);
                $crate::handles::Var::at(first)
            },]
            [$($ranges)* (<$ty as $crate::handles::Kind>::STORE, $handles.$field.value_reference(), 1),]
            [$($table)*
                $vars.push(
                    $crate::handles::Declaration::<$ty>::new(
                        stringify!($field).to_string(),
                        $handles.$field,
                        None,
                    )
                    .$head($($a)*) $( .$m($($ma)*) )*
                    .done(),
                );
                $crate::handles::push_enumeration(&mut $types, <$ty as $crate::handles::Kind>::enumeration());
            ]
            $($rest)*
        );
    };

    // All lines read: the struct, its handles and its table.
    (@entry [$(#[$meta:meta])* $vis:vis struct $Name:ident] [$next:ident $handles:ident $vars:ident $types:ident]
        [$($fields:tt)*] [$($records:tt)*] [$($alloc:tt)*] [$($ranges:tt)*] [$($table:tt)*]
    ) => {
        $(#[$meta])*
        #[allow(non_snake_case)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        $vis struct $Name { $($fields)* }

        $($records)*

        impl $Name {
            /// The handles, value references assigned in declaration order per store.
            pub const HANDLES: Self = {
                let mut $next = [0u32; 3];
                let $handles = $Name { $($alloc)* };
                $crate::handles::check_disjoint(&[$($ranges)*]);
                $handles
            };

            /// The name of a declared variable (for messages; it builds the table).
            pub fn name_of(handle: $crate::AnyVar) -> ::std::string::String {
                Self::declarations()
                    .0
                    .into_iter()
                    .find(|v| handle.is(v))
                    .map_or_else(|| format!("{handle:?}"), |v| v.name)
            }

            /// The variables in declaration order (the model description's), and the
            /// enumeration types they use in the order of their first use.
            pub fn declarations() -> (
                ::std::vec::Vec<$crate::Variable>,
                ::std::vec::Vec<$crate::EnumerationType>,
            ) {
                let $handles = Self::HANDLES;
                let mut $vars = ::std::vec::Vec::new();
                let mut $types = ::std::vec::Vec::new();
                $($table)*
                ($crate::handles::resolve_dependencies($vars), $types)
            }
        }
    };

    (@first [] $($default:tt)*) => { $($default)* };
    (@first [$vr:literal] $($default:tt)*) => { $vr };
    (@advance [] $($step:tt)*) => { $($step)* };
    (@advance [$vr:literal] $($step:tt)*) => { () };
}
