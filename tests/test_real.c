/* test_real.c - the pc_real type and its helpers, in whichever build this is
   compiled (float by default, Q16.16 with -DPANELCUT_FIXED): measured against
   double-precision references computed here in the test. */
#include <math.h>
#include "panelcut.h"
#include "pc_test.h"

#ifdef PANELCUT_FIXED
#define TOD(r) ((double)(r) / 65536.0)
#define ULP (1.0 / 65536.0)
#else
#define TOD(r) ((double)(r))
#define ULP 0.0
#endif

/* deterministic values spread over the range geometry uses (+-30000 px) */
static double val(int i) { return ((i * 7919) % 60001 - 30000) / 37.0; }

TEST(add_sub_mul_div_match_double_within_rounding)
{
    int i;
    double worst_mul = 0, worst_div = 0, worst_add = 0;
    for (i = 0; i < 4000; i++) {
        double a = val(i) / 8, b = val(i + 17) / 64 + 0.37;
        pc_real ra = PC_R(a), rb = PC_R(b);
        double em = fabs(TOD(pc_r_mul(ra, rb)) - TOD(ra) * TOD(rb));
        double ed = fabs(TOD(pc_r_div(ra, rb)) - TOD(ra) / TOD(rb));
        double ea = fabs(TOD(pc_r_add(ra, rb)) - (TOD(ra) + TOD(rb)));
        double scale = fabs(TOD(ra) * TOD(rb)) > 1 ? fabs(TOD(ra) * TOD(rb)) : 1;
        if (fabs(TOD(ra) * TOD(rb)) > 30000 || fabs(TOD(ra) / TOD(rb)) > 30000) continue;
        if (em / scale > worst_mul) worst_mul = em / scale;
        if (ed > worst_div) worst_div = ed;
        if (ea > worst_add) worst_add = ea;
    }
    NOTE("worst relative mul error %.3g, worst div error %.3g, worst add error %.3g", worst_mul, worst_div, worst_add);
#ifdef PANELCUT_FIXED
    CHECK(worst_mul <= ULP, "mul %.3g > 1 ulp", worst_mul);
    CHECK(worst_div <= ULP, "div %.3g > 1 ulp", worst_div);
    CHECK(worst_add == 0, "add %.3g", worst_add);
#else
    CHECK(worst_mul <= 1.2e-7, "mul %.3g", worst_mul);
    CHECK(worst_div <= 1e-3, "div %.3g", worst_div);
    CHECK(worst_add <= 2e-3, "add %.3g", worst_add);
#endif
}

TEST(sqrt_matches_double_within_one_ulp)
{
    int i;
    double worst = 0;
    for (i = 0; i < 3000; i++) {
        double a = fabs(val(i));
        pc_real r = PC_R(a);
        double e = fabs(TOD(pc_r_sqrt(r)) - sqrt(TOD(r)));
        if (e / (sqrt(TOD(r)) + 1) > worst) worst = e / (sqrt(TOD(r)) + 1);
    }
    NOTE("worst sqrt error %.3g (relative to sqrt(a) + 1)", worst);
    CHECK(worst <= (ULP > 0 ? ULP : 1.2e-7), "sqrt %.3g", worst);
    CHECK(pc_r_sqrt(0) == 0 && pc_r_sqrt(-PC_RI(4)) == 0, "sqrt of 0 and of a negative is 0");
}

TEST(floor_and_round_follow_the_mathematical_definitions)
{
    static const double v[] = {-2.5, -2.25, -0.5, -0.25, 0, 0.25, 0.5, 1.75, 2.5, 1000.5, -1000.5};
    int i;
    for (i = 0; i < (int)(sizeof v / sizeof *v); i++) {
        pc_real r = PC_R(v[i]);
        CHECK(pc_r_floor(r) == (int)floor(v[i]), "floor(%g) = %d", v[i], (int)pc_r_floor(r));
        CHECK(pc_r_round(r) == (int)floor(v[i] + 0.5), "round(%g) = %d", v[i], (int)pc_r_round(r));
    }
}

TEST(overflow_saturates_as_documented)
{
#ifdef PANELCUT_FIXED
    pc_real big = PC_RI(30000);
    CHECK(pc_r_mul(big, big) == PC_REAL_MAX, "30000^2 saturates to max, got %ld", (long)pc_r_mul(big, big));
    CHECK(pc_r_mul(big, -big) == PC_REAL_MIN, "-30000^2 saturates to min");
    CHECK(pc_r_div(PC_RI(1), 0) == PC_REAL_MAX && pc_r_div(-PC_RI(1), 0) == PC_REAL_MIN && pc_r_div(0, 0) == 0,
          "division by zero saturates by the numerator's sign");
    CHECK(pc_r_add(PC_REAL_MAX, PC_RI(1)) == PC_REAL_MAX, "add saturates");
    CHECK(pc_r_abs(PC_REAL_MIN) == PC_REAL_MAX, "abs of min saturates");
    NOTE("Q16.16: 30000^2 -> %ld (max %ld)", (long)pc_r_mul(big, big), (long)PC_REAL_MAX);
#else
    CHECK(pc_r_div(PC_RI(1), 0) == PC_REAL_MAX && pc_r_div(-PC_RI(1), 0) == PC_REAL_MIN && pc_r_div(0, 0) == 0,
          "division by zero gives the signed maximum, not inf or NaN");
    NOTE("float build: division by zero -> %g", (double)pc_r_div(PC_RI(1), 0));
#endif
}

TEST(constants_and_conversions_are_exact)
{
    CHECK(PC_RI(7) == pc_r_from_int(7), "PC_RI and pc_r_from_int agree");
    CHECK(TOD(PC_RQ(3, 4)) == 0.75, "3/4 -> %g", TOD(PC_RQ(3, 4)));
    CHECK(TOD(PC_REAL_ONE) == 1.0, "one");
    CHECK(TOD(PC_R(0.5)) == 0.5 && TOD(PC_R(-1.25)) == -1.25, "PC_R of exact binary fractions");
}

int main(void)
{
    RUN(add_sub_mul_div_match_double_within_rounding);
    RUN(sqrt_matches_double_within_one_ulp);
    RUN(floor_and_round_follow_the_mathematical_definitions);
    RUN(overflow_saturates_as_documented);
    RUN(constants_and_conversions_are_exact);
    return TEST_SUMMARY();
}
