# BModes import (input/bmodes.c), the model writer (input/model_write.c) and `aeroblade convert` (cli/cmd_convert.c).
ab_test(test_input_bmodes SOURCES test_bmodes.c LIBS ab_input LABELS input)
ab_test(test_convert_cli SOURCES test_convert_cli.c LIBS ab_core ab::cjson LABELS input cli)
add_dependencies(test_convert_cli aeroblade)
