/* Status strings and version: the contract every solver's return codes rely on. */
#include <string.h>

#include "testutil.h"

START_TEST(test_status_strings)
{
    const int codes[] = {CPOSE_ERR_INVALID_ARG, CPOSE_ERR_NONFINITE, CPOSE_ERR_DEGENERATE,
                         CPOSE_ERR_NO_CONVERGENCE, CPOSE_ERR_BUFFER_TOO_SMALL, CPOSE_ERR_TOO_FEW_POINTS,
                         CPOSE_ERR_NO_SOLUTION, CPOSE_ERR_SINGULAR, CPOSE_ERR_NOT_SUPPORTED};
    const int n = (int)(sizeof codes / sizeof codes[0]);
    for (int i = 0; i < n; ++i) {
        const char *s = cpose_status_str(codes[i]);
        ck_assert_ptr_nonnull(s);
        ck_assert_str_ne(s, "unknown error");
        for (int j = 0; j < i; ++j) ck_assert_str_ne(s, cpose_status_str(codes[j]));
    }
    ck_assert_str_eq(cpose_status_str(CPOSE_OK), "ok");
    ck_assert_str_eq(cpose_status_str(7), "ok");
    ck_assert_str_eq(cpose_status_str(-12345), "unknown error");
}
END_TEST

START_TEST(test_version)
{
    ck_assert_str_eq(cpose_version(), CPOSE_VERSION_STRING);
    ck_assert_int_eq(cpose_version_number(),
                     CPOSE_VERSION_MAJOR * 10000 + CPOSE_VERSION_MINOR * 100 + CPOSE_VERSION_PATCH);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("core");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_status_strings);
    tcase_add_test(tc, test_version);
    suite_add_tcase(s, tc);
    return tu_run_suite(s);
}
