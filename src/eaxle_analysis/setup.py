from setuptools import find_packages, setup

package_name = "eaxle_analysis"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{package_name}"]),
        (f"share/{package_name}", ["package.xml"]),
    ],
    python_requires=">=3.10",
    install_requires=[
        "eaxle_params",
        "eaxle_model",
        "eaxle_plant",
        "eaxle_runtime",
        "numpy>=1.26",
        "matplotlib>=3.7",
        "PyYAML>=6.0",
        "rosbags>=0.10.4",
        "mcap>=1.1",
    ],
    zip_safe=True,
    maintainer="eaxle maintainers",
    maintainer_email="maintainers@users.noreply.eaxle.example",
    description="Metrics, figures and reports of the eaxle axle and its runs",
    license="Apache-2.0",
    tests_require=["pytest", "hypothesis", "eaxle_runtime"],
)
