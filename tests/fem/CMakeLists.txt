ab_test(test_fem SOURCES test_fem.c LIBS ab_fem)
ab_test(test_fem_factored SOURCES test_fem_factored.c LIBS ab_fem)
