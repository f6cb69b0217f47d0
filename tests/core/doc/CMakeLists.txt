skeletonlab_add_test(NAME core_doc_tests
  SOURCES
    doc_test_edits.cc
    batch_test.cc
    clipboard_test.cc
    document_test.cc
    prepared_commit_test.cc
    history_test.cc
    selection_test.cc
    two_users_random_test.cc
  LIBS skeletonlab::core_doc skeletonlab::core_ops)
