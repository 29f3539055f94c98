// The contact list's fields declared once (model/contact_list.hpp, each model's History<D>::fields): resize,
// reserve, the copy of a slot, the swap of its two ends and the groups a list holds follow from the declarations,
// for every field of every registered model.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <type_traits>

#include "model/contact_list.hpp"

namespace rockdem {
namespace {

/// A value of type T that differs with `seed` in every byte that matters (every component non-zero).
template <int D, typename T>
T sample(int seed) {
    const real s = 1.0 + seed;
    if constexpr (std::is_same_v<T, PairLoad<2>>) {
        return PairLoad<2>{Vec2{{s, -2 * s}}, {3 * s, -4 * s}};
    } else if constexpr (std::is_same_v<T, PairLoad<3>>) {
        return PairLoad<3>{Vec3{{s, -2 * s, 3 * s}}, Vec3{{-4 * s, 5 * s, -6 * s}}, {7 * s, 8 * s}};
    } else if constexpr (std::is_same_v<T, Vec2>) {
        return Vec2{{s, -3 * s}};
    } else if constexpr (std::is_same_v<T, Vec3>) {
        return Vec3{{s, -3 * s, 5 * s}};
    } else if constexpr (std::is_same_v<T, std::uint8_t>) {
        return std::uint8_t(1 + seed % 15);
    } else {
        return T(1 + seed);
    }
}

template <typename T>
bool same_bytes(const T& a, const T& b) {
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// The value a declared swap rule gives (written out, not through swapped_value).
template <int D, typename T>
T expected_after_swap(const T& v, SwapRule rule) {
    if constexpr (std::is_same_v<T, PairLoad<D>>) {
        return rule == SwapRule::Swapped ? v.swapped() : v;
    } else if constexpr (std::is_floating_point_v<T> || std::is_same_v<T, Vec<D>>) {
        if (rule == SwapRule::Negate || (rule == SwapRule::NegateIn3D && D == 3)) return T(-1.0 * v);
        return v;
    } else {
        return v;
    }
}

/// A list that holds every registered model's history (and the couples), with `n` slots of distinct values.
template <int D>
ContactList<D> full_list(std::size_t n) {
    ContactList<D> c;
    for (std::size_t m = 0; m < ContactModels::count; ++m) c.use_model(m);
    for (std::size_t k = 0; k < n; ++k) c.push_back(Index(k), Index(k + 1), 0, 0);
    int field = 0;
    c.for_each_field([&](const auto& f, auto& owner) {
        using T = typename std::remove_cvref_t<decltype(f)>::value_type;
        auto& a = owner.*f.array;
        for (std::size_t k = 0; k < n; ++k) a[k] = sample<D, T>(100 * field + int(k));
        ++field;
    });
    return c;
}

template <int D>
int field_count(const ContactList<D>& c) {
    int n = 0;
    c.for_each_field([&](const auto&, const auto&) { ++n; });
    return n;
}

template <int D>
void check_declarations() {
    SCOPED_TRACE(D);
    ContactList<D> c = full_list<D>(3);
    // Every array the list holds has the list's length.
    c.for_each_field([&](const auto& f, const auto& owner) { EXPECT_EQ((owner.*f.array).size(), 3u) << f.name; });
    // The shared fields and their rules, as docs/method.md states them.
    int shared = 0;
    bool couple_declared = false;
    c.for_each_field([&](const auto& f, const auto& owner) {
        if constexpr (std::is_same_v<std::remove_cvref_t<decltype(owner)>, ContactList<D>>) {
            const std::string name = f.name;
            if (name == "couple") {
                couple_declared = true;
                EXPECT_EQ(f.swap, SwapRule::Negate);
                return;
            }
            ++shared;
            if (name == "shear_displacement") EXPECT_EQ(f.swap, SwapRule::NegateIn3D);
            else if (name == "load") EXPECT_EQ(f.swap, SwapRule::Swapped);
            else EXPECT_EQ(f.swap, SwapRule::Keep) << name;
        }
    });
    EXPECT_EQ(shared, 9);
    bool any_moment = false;
    ContactModels::for_each([&](auto model, std::size_t) { any_moment = any_moment || decltype(model)::carries_moment; });
    EXPECT_EQ(couple_declared, D == 3 && any_moment);  // 2D: the couple lives in PairLoad<2>'s two torques

    // resize: the slots kept keep every field; the new ones have each field's fresh value.
    const ContactList<D> before = c;
    c.resize(5);
    int field = 0;
    c.for_each_field([&](const auto& f, const auto& owner) {
        const auto& a = owner.*f.array;
        ASSERT_EQ(a.size(), 5u) << f.name;
        for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(same_bytes(a[k], sample<D, std::remove_cvref_t<decltype(a[k])>>(100 * field + int(k)))) << f.name;
        for (std::size_t k = 3; k < 5; ++k) EXPECT_TRUE(same_bytes(a[k], f.fresh)) << f.name;
        ++field;
    });
    EXPECT_EQ(c.bond_strength_factor[4], 1.0f);  // a fresh slot's bond has the pair's own strengths

    // push_back_copy into a list that held none of the models' histories: it takes them on, slot by slot.
    ContactList<D> copy;
    copy.push_back(7, 9, 0, 0);
    copy.push_back_copy(before, 2);
    copy.push_back_copy(before, 0);
    EXPECT_EQ(field_count(copy), field_count(before));
    field = 0;
    copy.for_each_field([&](const auto& f, const auto& owner) {
        using T = typename std::remove_cvref_t<decltype(f)>::value_type;
        const auto& a = owner.*f.array;
        ASSERT_EQ(a.size(), 3u) << f.name;
        if (std::string(f.name) != "i" && std::string(f.name) != "j") {
            EXPECT_TRUE(same_bytes(a[0], f.fresh)) << f.name;
        }
        EXPECT_TRUE(same_bytes(a[1], sample<D, T>(100 * field + 2))) << f.name;
        EXPECT_TRUE(same_bytes(a[2], sample<D, T>(100 * field + 0))) << f.name;
        ++field;
    });

    // swap_ends: every field by its declared rule, the others' slots untouched.
    ContactList<D> swapped = before;
    swapped.swap_ends(1);
    field = 0;
    swapped.for_each_field([&](const auto& f, const auto& owner) {
        using T = typename std::remove_cvref_t<decltype(f)>::value_type;
        const auto& a = owner.*f.array;
        EXPECT_TRUE(same_bytes(a[1], expected_after_swap<D>(sample<D, T>(100 * field + 1), f.swap))) << f.name;
        EXPECT_TRUE(same_bytes(a[0], sample<D, T>(100 * field + 0))) << f.name;
        ++field;
    });
    if constexpr (D == 3) {
        EXPECT_EQ(swapped.shear_displacement[1][0], -before.shear_displacement[1][0]);
    } else {
        EXPECT_EQ(swapped.shear_displacement[1], before.shear_displacement[1]);
    }
    EXPECT_EQ(swapped.load[1].torque_on(0), before.load[1].torque_on(1));

    // A list that uses only the brittle law holds no other model's arrays: they stay empty whatever it does.
    ContactList<D> plain;
    for (int k = 0; k < 4; ++k) plain.push_back(k, k + 1, 0, 0);
    plain.resize(6), plain.reserve(10), plain.swap_ends(2), plain.separate(1);
    EXPECT_EQ(field_count(plain), 9);
    EXPECT_TRUE(plain.couple.empty());
    auto all_empty = [](const auto& history) {
        bool empty = true;
        std::apply([&](const auto&... f) { ((empty = empty && (history.*f.array).empty()), ...); }, history.fields());
        return empty;
    };
    bool histories_empty = true;
    std::apply([&](const auto&... h) { ((histories_empty = histories_empty && all_empty(h)), ...); }, plain.history);
    EXPECT_TRUE(histories_empty);
    for (std::size_t m = 1; m < ContactModels::count; ++m) EXPECT_FALSE(plain.uses_model(m));
}

TEST(ContactList, FieldsDeclaredOnceDriveResizeCopyAndSwap2D) { check_declarations<2>(); }
TEST(ContactList, FieldsDeclaredOnceDriveResizeCopyAndSwap3D) { check_declarations<3>(); }

}  // namespace
}  // namespace rockdem
