//! Waypoint CSV: accepted layouts and one error per malformed case.

use std::io::Write;

use mecanum_trajectories::{Heading, Spline, Trajectory, TrajectoryError};

/// Parses `text` and returns the (line, message) of the expected CSV error.
fn csv_error(text: &str) -> (usize, String) {
    match Spline::from_csv_str(text, Heading::Tangent) {
        Err(TrajectoryError::Csv {
            path: None,
            line,
            message,
        }) => (line, message),
        other => panic!("expected a CSV error for {text:?}, got {other:?}"),
    }
}

#[test]
fn accepts_comments_blank_lines_whitespace_and_crlf() {
    let text =
        "# my path\r\n\r\n  t , x ,y \r\n0, 0.0, 0\r\n# halfway\r\n\r\n1.5 ,1e0, 0.5\r\n3,2,0\r\n";
    let spline = Spline::from_csv_str(text, Heading::Fixed(0.0)).unwrap();
    assert_eq!((spline.start_time(), spline.end_time()), (0.0, 3.0));
    let r = spline.reference(1.5);
    assert!((r.pose.x - 1.0).abs() < 1e-15 && (r.pose.y - 0.5).abs() < 1e-15);
}

#[test]
fn accepts_a_byte_order_mark() {
    assert!(Spline::from_csv_str("\u{feff}t,x,y\n0,0,0\n1,1,1\n", Heading::Tangent).is_ok());
}

#[test]
fn header_is_required_with_exact_names() {
    assert_eq!(
        csv_error("0,0,0\n1,1,1\n"),
        (
            1,
            "expected the header `t,x,y` or `t,x,y,theta`, found `0,0,0`".into()
        )
    );
    assert_eq!(csv_error("# c\ntime,x,y\n0,0,0\n").0, 2);
    assert_eq!(csv_error("t,y,x\n0,0,0\n1,1,1\n").0, 1);
    assert_eq!(csv_error("t,x,y,z\n0,0,0,0\n1,1,1,1\n").0, 1);
    let (line, message) = csv_error("");
    assert_eq!(line, 1);
    assert!(message.contains("found no data"), "{message}");
    assert!(
        csv_error("# only a comment\n\n")
            .1
            .contains("found no data")
    );
}

#[test]
fn each_malformed_row_is_reported_with_its_line_and_column() {
    let cases = [
        (
            "t,x,y\n0,0,0\n1,1\n",
            3,
            "expected 3 columns `t,x,y`, found 2 in `1,1`",
        ),
        (
            "t,x,y\n0,0,0\n1,1,1,1\n",
            3,
            "expected 3 columns `t,x,y`, found 4 in `1,1,1,1`",
        ),
        (
            "t,x,y\n0,0,0\n\n1,abc,1\n",
            4,
            "column `x`: `abc` is not a number",
        ),
        ("t,x,y\n0,0,\n1,1,1\n", 2, "column `y`: `` is not a number"),
        (
            "t,x,y\nzero,0,0\n1,1,1\n",
            2,
            "column `t`: `zero` is not a number",
        ),
        (
            "t,x,y\n0,0,0\n1,inf,1\n",
            3,
            "column `x`: `inf` is not a finite number",
        ),
        (
            "t,x,y\n0,0,NaN\n1,1,1\n",
            2,
            "column `y`: `NaN` is not a finite number",
        ),
        (
            "t,x,y\n0,0,0\n# c\n1,1,1\n1,2,2\n",
            5,
            "column `t`: 1 is not greater than 1 on line 4 (times must increase strictly)",
        ),
        (
            "t,x,y\n0,0,0\n-1,1,1\n",
            3,
            "column `t`: -1 is not greater than 0 on line 2 (times must increase strictly)",
        ),
        (
            "t,x,y\n0,0,0\n",
            2,
            "found 1 waypoint row(s), at least 2 are needed",
        ),
        (
            "t,x,y\n",
            1,
            "found 0 waypoint row(s), at least 2 are needed",
        ),
        (
            "t,x,y,theta\n0,0,0,0\n1,1,1,east\n",
            3,
            "column `theta`: `east` is not a number",
        ),
        (
            "t,x,y,theta\n0,0,0,inf\n1,1,1,0\n",
            2,
            "column `theta`: `inf` is not a finite number",
        ),
        (
            "t,x,y,theta\n0,0,0,0\n1,1,1\n",
            3,
            "expected 4 columns `t,x,y,theta`, found 3 in `1,1,1`",
        ),
        (
            "t,x,y,heading\n0,0,0,0\n1,1,1,0\n",
            1,
            "expected the header `t,x,y` or `t,x,y,theta`, found `t,x,y,heading`",
        ),
        (
            "t,x,y,theta\n0,0,0,0\n",
            2,
            "found 1 waypoint row(s), at least 2 are needed",
        ),
    ];
    for (text, line, message) in cases {
        assert_eq!(csv_error(text), (line, message.to_string()), "for {text:?}");
    }
}

#[test]
fn errors_from_a_file_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("waypoints.csv");
    let mut file = std::fs::File::create(&path).unwrap();
    write!(file, "t,x,y\n0,0,0\n1,1,1\n2,abc,0\n").unwrap();
    drop(file);
    let err = Spline::from_csv_path(&path, Heading::Tangent).unwrap_err();
    assert!(matches!(&err, TrajectoryError::Csv { path: Some(p), line: 4, .. } if *p == path));
    assert_eq!(
        err.to_string(),
        format!(
            "{} line 4: column `x`: `abc` is not a number",
            path.display()
        )
    );

    let missing = dir.path().join("missing.csv");
    let err = Spline::from_csv_path(&missing, Heading::Tangent).unwrap_err();
    assert!(matches!(&err, TrajectoryError::Io { path, .. } if *path == missing));
    assert!(
        err.to_string()
            .starts_with(&format!("cannot read {}", missing.display()))
    );
}

#[test]
fn a_good_file_loads() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ok.csv");
    std::fs::write(&path, "t,x,y\n0,0,0\n2,1,0.5\n4,2,0\n").unwrap();
    let spline = Spline::from_csv_path(&path, Heading::Tangent).unwrap();
    assert_eq!(spline.end_time(), 4.0);
    assert_eq!(
        Spline::parse_csv("t,x,y\n0,0,0\n2,1,0.5\n4,2,0\n")
            .unwrap()
            .points
            .len(),
        3
    );
}

#[test]
fn a_theta_column_is_read_with_the_waypoints() {
    let rows = Spline::parse_csv("t, x, y, theta\n0,0,0,0.5\n1,1,0,-3.1\n").unwrap();
    assert_eq!(rows.points.len(), 2);
    assert_eq!(rows.theta, Some(vec![0.5, -3.1]));
    assert_eq!(
        Spline::parse_csv("t,x,y\n0,0,0\n1,1,0\n").unwrap().theta,
        None
    );
}
